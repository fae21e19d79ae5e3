//! The computations: each on a blocking thread, a bounded number at once, with its progress
//! readable and itself cancellable by its id, stopped at the time limit or when its client goes.
//!
//! A client names a computation by sending `X-Edrill-Job: ID` (letters, digits, `-`, up to 64)
//! with it; `GET /api/progress/ID` then answers `{"fraction": f}`, and `DELETE /api/progress/ID`
//! stops it (its call answers `cancelled`). A client that closes its connection drops the call,
//! which stops the computation at its next step. The share done comes from the study's
//! [`edrill_study::Progress`], so a computation that reports none (a plan, a pullback: a few
//! milliseconds) stops only at its end.

use crate::api::ApiError;
use crate::{Limits, State};
use axum::Json;
use axum::extract::{FromRequestParts, Path, State as Shared};
use axum::http::StatusCode;
use axum::http::request::Parts;
use serde_json::{Value, json};
use std::collections::HashMap;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The header that names a computation.
pub const JOB_HEADER: &str = "x-edrill-job";

/// One computation's progress and stop flag.
#[derive(Debug, Default)]
pub struct Job {
    fraction: AtomicU64,
    stop: AtomicBool,
    timed_out: AtomicBool,
}

impl Job {
    /// The share done, 0 to 1.
    pub fn fraction(&self) -> f64 {
        f64::from_bits(self.fraction.load(Ordering::Relaxed))
    }

    /// Asks it to stop.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// The running and waiting computations.
#[derive(Debug)]
pub struct Jobs {
    slots: Arc<tokio::sync::Semaphore>,
    waiting: AtomicUsize,
    named: Mutex<HashMap<String, Arc<Job>>>,
}

impl Jobs {
    /// Room for `limits.computations` at once.
    pub fn new(limits: &Limits) -> Self {
        Jobs {
            slots: Arc::new(tokio::sync::Semaphore::new(limits.computations.max(1))),
            waiting: AtomicUsize::new(0),
            named: Mutex::new(HashMap::new()),
        }
    }

    fn get(&self, id: &str) -> Option<Arc<Job>> {
        self.named.lock().ok()?.get(id).cloned()
    }
}

/// The id a request gives its computation, if any.
pub struct JobId(pub Option<String>);

impl<S: Send + Sync> FromRequestParts<S> for JobId {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, Self::Rejection> {
        let Some(value) = parts.headers.get(JOB_HEADER) else {
            return Ok(JobId(None));
        };
        let id = value.to_str().unwrap_or("");
        if id.is_empty()
            || id.len() > 64
            || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
        {
            return Err(ApiError::request(
                "X-Edrill-Job: expected an id of letters, digits and '-', up to 64",
            ));
        }
        Ok(JobId(Some(id.to_string())))
    }
}

/// Stops the job and forgets its id when the call ends, answered or dropped.
struct Ending<'a> {
    jobs: &'a Jobs,
    id: Option<String>,
    job: Arc<Job>,
}

impl Drop for Ending<'_> {
    fn drop(&mut self) {
        self.job.stop();
        if let (Some(id), Ok(mut named)) = (&self.id, self.jobs.named.lock()) {
            named.remove(id);
        }
    }
}

/// One call waiting for a slot, counted out when dropped.
struct Waiting<'a>(&'a AtomicUsize);

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Runs `work` on a blocking thread when one is free, with a progress that stops it when its
/// client goes, its id is cancelled or the time limit passes.
pub async fn run<T: Send + 'static>(
    state: &State,
    id: JobId,
    work: impl FnOnce(&mut dyn edrill_study::Progress) -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    let jobs = &state.jobs;
    let limit = state.limits.compute_time;
    let job = Arc::new(Job::default());
    if let Some(id) = &id.0 {
        let mut named = jobs.named.lock().map_err(|_| {
            ApiError::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                "internal",
                "a job table was poisoned".into(),
            )
        })?;
        if named.contains_key(id) {
            return Err(ApiError::request(format!(
                "X-Edrill-Job: {id:?} is already running"
            )));
        }
        named.insert(id.clone(), job.clone());
    }
    let _ending = Ending {
        jobs,
        id: id.0,
        job: job.clone(),
    };
    if jobs.waiting.fetch_add(1, Ordering::SeqCst) >= state.limits.waiting {
        jobs.waiting.fetch_sub(1, Ordering::SeqCst);
        return Err(ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "busy",
            format!(
                "busy: {} computations waiting already; try again",
                state.limits.waiting
            ),
        ));
    }
    // Counted out when a slot is had, or when the call is dropped while it waits (a client
    // that goes, a page that aborts its last recompute).
    let waiting = Waiting(&jobs.waiting);
    let permit = jobs.slots.clone().acquire_owned().await;
    drop(waiting);
    let permit = permit.map_err(|_| {
        ApiError::new(
            StatusCode::SERVICE_UNAVAILABLE,
            "busy",
            "the server is stopping".into(),
        )
    })?;
    let start = Instant::now();
    let worker = job.clone();
    let ran = tokio::task::spawn_blocking(move || {
        let _permit = permit;
        let mut progress = |fraction: f64| {
            worker
                .fraction
                .store(fraction.clamp(0.0, 1.0).to_bits(), Ordering::Relaxed);
            if start.elapsed() > limit {
                worker.timed_out.store(true, Ordering::Relaxed);
            }
            if worker.stopped() || worker.timed_out.load(Ordering::Relaxed) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        };
        work(&mut progress)
    })
    .await;
    if job.timed_out.load(Ordering::Relaxed) {
        return Err(ApiError::new(
            StatusCode::GATEWAY_TIMEOUT,
            "timeout",
            format!(
                "the computation ran past the server's limit of {:.0} s and was stopped",
                limit.as_secs_f64()
            ),
        ));
    }
    if job.stopped() {
        return Err(ApiError::new(
            StatusCode::CONFLICT,
            "cancelled",
            "the computation was cancelled".into(),
        ));
    }
    ran.map_err(|e| {
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            format!("the computation failed: {e}"),
        )
    })?
}

/// `GET /api/progress/<id>`: `{"fraction": f}` of a running computation.
pub async fn progress(
    Shared(state): Shared<Arc<State>>,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let job = state.jobs.get(&id).ok_or_else(|| no_job(&id))?;
    Ok(Json(json!({ "fraction": job.fraction() })))
}

/// `DELETE /api/progress/<id>`: stops a running computation.
pub async fn cancel(
    Shared(state): Shared<Arc<State>>,
    Path(id): Path<String>,
) -> Result<Json<Value>, ApiError> {
    let job = state.jobs.get(&id).ok_or_else(|| no_job(&id))?;
    job.stop();
    Ok(Json(json!({ "cancelled": id })))
}

fn no_job(id: &str) -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        "request",
        format!("no computation {id:?} is running"),
    )
}
