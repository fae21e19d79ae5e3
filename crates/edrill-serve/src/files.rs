//! The scenario files of DIR: listed, read and written, never outside it.
//!
//! A name is one file name in DIR ending in `.toml`: no folder, no `..`, no hidden file, and a
//! symbolic link that leads out of DIR is refused. A read answers the text and its version
//! (`ETag`, a hash of the text); a write (`PUT`) sent with `If-Match` is refused when the file
//! changed since that version (another client saved it), so no save is lost unseen. The text is
//! validated as a scenario first; it is written to a temporary file beside it and renamed, the
//! previous text kept as `NAME.bak`: a file is written whole or not at all.

use crate::State;
use crate::api::ApiError;
use axum::Json;
use axum::extract::rejection::StringRejection;
use axum::extract::{Path, State as Shared};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Value, json};
use std::hash::{DefaultHasher, Hash, Hasher};
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

/// The largest scenario file read, bytes.
const MAX_FILE: u64 = 1 << 20;

/// A text's version: a hash, quoted as an `ETag` is.
pub fn version(text: &str) -> String {
    let mut h = DefaultHasher::new();
    text.hash(&mut h);
    format!("\"{:016x}\"", h.finish())
}

fn refused(status: StatusCode, message: String) -> ApiError {
    ApiError::new(status, "file", message)
}

/// The path of `name` in DIR, or why it is refused.
pub fn resolve(state: &State, name: &str) -> Result<PathBuf, ApiError> {
    let plain = !name.is_empty()
        && name.len() <= 255
        && !name.starts_with('.')
        && name.ends_with(".toml")
        && !name.contains(['/', '\\', '\0']);
    if !plain {
        return Err(refused(
            StatusCode::BAD_REQUEST,
            format!(
                "{name:?}: expected a file name in the folder served, ending in .toml, with no \
                 folder in it"
            ),
        ));
    }
    let path = state.dir.join(name);
    if let Ok(real) = path.canonicalize()
        && !real.starts_with(&state.dir)
    {
        return Err(refused(
            StatusCode::FORBIDDEN,
            format!("{name}: a link to a file outside the folder served"),
        ));
    }
    Ok(path)
}

/// `GET /api/files`: the `.toml` files of DIR, by name.
pub async fn list(Shared(state): Shared<Arc<State>>) -> Result<Json<Value>, ApiError> {
    let entries = std::fs::read_dir(&state.dir).map_err(|e| {
        refused(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("{}: {e}", state.dir.display()),
        )
    })?;
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| resolve(&state, n).is_ok_and(|p| p.is_file()))
        .collect();
    names.sort();
    Ok(Json(
        json!({ "dir": state.dir.display().to_string(), "files": names }),
    ))
}

fn read_text(state: &State, name: &str) -> Result<(PathBuf, Option<String>), ApiError> {
    let path = resolve(state, name)?;
    let meta = match std::fs::metadata(&path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok((path, None)),
        Err(e) => return Err(refused(StatusCode::FORBIDDEN, format!("{name}: {e}"))),
    };
    if !meta.is_file() || meta.len() > MAX_FILE {
        return Err(refused(
            StatusCode::FORBIDDEN,
            format!("{name}: not a scenario file of at most {MAX_FILE} bytes"),
        ));
    }
    let text = std::fs::read_to_string(&path)
        .map_err(|e| refused(StatusCode::FORBIDDEN, format!("{name}: {e}")))?;
    Ok((path, Some(text)))
}

/// `GET /api/files/<name>`: the file's text, its version in `ETag`.
pub async fn read(
    Shared(state): Shared<Arc<State>>,
    Path(name): Path<String>,
) -> Result<Response, ApiError> {
    let (_, text) = read_text(&state, &name)?;
    let text = text.ok_or_else(|| {
        refused(
            StatusCode::NOT_FOUND,
            format!("{name}: no such file in the folder served"),
        )
    })?;
    Ok((
        [
            (header::CONTENT_TYPE, "application/toml".to_string()),
            (header::ETAG, version(&text)),
        ],
        text,
    )
        .into_response())
}

/// `PUT /api/files/<name>`: writes a valid scenario whole, the old text kept as `NAME.bak`;
/// with `If-Match`, only over that version (`If-Match: *` or none: over any); with
/// `If-None-Match: *`, only as a new file.
pub async fn write(
    Shared(state): Shared<Arc<State>>,
    Path(name): Path<String>,
    headers: HeaderMap,
    body: Result<String, StringRejection>,
) -> Result<Response, ApiError> {
    let text = body.map_err(|r| ApiError::new(r.status(), "request", r.body_text()))?;
    let path = resolve(&state, &name)?;
    edrill_scenario::parse_within(&name, &text, &state.dir)?;
    let _one_at_a_time = state.saves.lock().await;
    let (_, old) = read_text(&state, &name)?;
    let header = |name| {
        headers
            .get(name)
            .and_then(|v: &axum::http::HeaderValue| v.to_str().ok())
    };
    if header(header::IF_NONE_MATCH) == Some("*") && old.is_some() {
        return Err(refused(
            StatusCode::PRECONDITION_FAILED,
            format!("{name} exists already: save under another name, or open it first"),
        ));
    }
    let expected = header(header::IF_MATCH);
    if let Some(expected) = expected.filter(|e| *e != "*") {
        let now = old.as_deref().map(version);
        if now.as_deref() != Some(expected) {
            return Err(refused(
                StatusCode::PRECONDITION_FAILED,
                format!(
                    "{name} changed since it was opened (saved from elsewhere): reload it, or \
                     save under another name"
                ),
            ));
        }
    }
    let write = |path: &std::path::Path, text: &str| -> std::io::Result<()> {
        let mut tmp = tempfile::Builder::new()
            .prefix(".edrill-")
            .suffix(".tmp")
            .tempfile_in(&state.dir)?;
        tmp.write_all(text.as_bytes())?;
        tmp.as_file().sync_all()?;
        tmp.persist(path).map_err(|e| e.error)?;
        Ok(())
    };
    let failed = |e: std::io::Error| {
        refused(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("{name}: not written ({e}); the file is as it was"),
        )
    };
    if let Some(old) = &old {
        write(&state.dir.join(format!("{name}.bak")), old).map_err(failed)?;
    }
    write(&path, &text).map_err(failed)?;
    let status = if old.is_some() {
        StatusCode::OK
    } else {
        StatusCode::CREATED
    };
    Ok((
        status,
        [(header::ETAG, version(&text))],
        Json(json!({ "saved": name, "backup": old.is_some().then(|| format!("{name}.bak")) })),
    )
        .into_response())
}
