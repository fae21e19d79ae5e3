//! The planner's server on a real socket (127.0.0.1 only), spoken to in raw HTTP/1.1: who may
//! call it, what it refuses and how, files kept inside its folder, saves that cannot be lost,
//! computations stopped by their client, their id or the time limit, and many clients at once.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use edrill_serve::{Config, Limits, Server};

struct Running {
    addr: SocketAddr,
    token: String,
    dir: tempfile::TempDir,
}

/// A server on 127.0.0.1 (any free port) over a new folder holding the crossing example.
fn start(limits: Limits) -> Running {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("crossing.toml"),
        edrill_scenario::example("crossing").unwrap().text,
    )
    .unwrap();
    let mut config = Config::loopback(dir.path().to_path_buf(), 0);
    config.limits = limits;
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let runtime = tokio::runtime::Runtime::new().unwrap();
        runtime.block_on(async move {
            let server = Server::bind(config).await.unwrap();
            tx.send((server.local_addr(), server.state().token.clone()))
                .unwrap();
            server.run(std::future::pending()).await.unwrap();
        });
    });
    let (addr, token) = rx.recv().unwrap();
    Running { addr, token, dir }
}

struct Answer {
    status: u16,
    headers: Vec<(String, String)>,
    body: String,
}

impl Answer {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }

    fn json(&self) -> serde_json::Value {
        serde_json::from_str(&self.body).unwrap_or_else(|e| panic!("{e}: {}", self.body))
    }

    /// The refusal's kind, and that it is the API's JSON.
    fn refusal(&self) -> String {
        let j = self.json();
        assert!(
            j["error"]["message"]
                .as_str()
                .is_some_and(|m| !m.is_empty()),
            "{} {}",
            self.status,
            &self.body[..self.body.len().min(300)]
        );
        j["error"]["kind"].as_str().unwrap().to_string()
    }
}

/// Sends `raw` (a whole request) and reads the answer to the end.
fn send(addr: SocketAddr, raw: &[u8]) -> Answer {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    s.write_all(raw).unwrap();
    let mut out = Vec::new();
    s.read_to_end(&mut out).unwrap();
    parse(&out)
}

fn parse(out: &[u8]) -> Answer {
    let text = String::from_utf8_lossy(out);
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    let mut lines = head.lines();
    let status = lines.next().unwrap()[9..12].parse().unwrap();
    let headers = lines
        .filter_map(|l| l.split_once(": "))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Answer {
        status,
        headers,
        body: body.to_string(),
    }
}

impl Running {
    fn host(&self) -> String {
        format!("127.0.0.1:{}", self.addr.port())
    }

    /// A request with the token in its header, `extra` headers and `body`.
    fn request(&self, method: &str, path: &str, extra: &[(&str, &str)], body: &str) -> Answer {
        let mut raw = format!(
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nX-Edrill-Token: {}\r\n\
             Content-Length: {}\r\n",
            self.host(),
            self.token,
            body.len()
        );
        for (k, v) in extra {
            raw.push_str(&format!("{k}: {v}\r\n"));
        }
        raw.push_str("\r\n");
        raw.push_str(body);
        send(self.addr, raw.as_bytes())
    }

    fn post(&self, path: &str, body: &serde_json::Value) -> Answer {
        self.request(
            "POST",
            path,
            &[("Content-Type", "application/json")],
            &body.to_string(),
        )
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
}

fn crossing() -> &'static str {
    edrill_scenario::example("crossing").unwrap().text
}

fn quick() -> Limits {
    Limits::default()
}

#[test]
fn the_token_the_host_and_the_origin_are_checked_on_every_call() {
    let s = start(quick());
    let host = s.host();
    // No token, a wrong one: refused with the API's JSON, and the security headers.
    let bare = |extra: &str| {
        send(
            s.addr,
            format!("GET /api/files HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n{extra}\r\n")
                .as_bytes(),
        )
    };
    let a = bare("");
    assert_eq!((a.status, a.refusal().as_str()), (403, "token"));
    assert!(
        a.header("content-security-policy")
            .unwrap()
            .contains("default-src 'none'")
    );
    assert_eq!(a.header("x-frame-options"), Some("DENY"));
    assert_eq!(bare("X-Edrill-Token: 00\r\n").status, 403);
    let wrong_cookie = format!("Cookie: edrill-token-1={}\r\n", s.token);
    assert_eq!(bare(&wrong_cookie).status, 403, "another port's cookie");
    // The right token in the header, the query, this port's cookie.
    assert_eq!(
        bare(&format!("X-Edrill-Token: {}\r\n", s.token)).status,
        200
    );
    let q = send(
        s.addr,
        format!(
            "GET /api/files?token={} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n",
            s.token
        )
        .as_bytes(),
    );
    assert_eq!(q.status, 200);
    let cookie = format!(
        "Cookie: a=b; edrill-token-{}={}\r\n",
        s.addr.port(),
        s.token
    );
    assert_eq!(bare(&cookie).status, 200);
    // The URL's token sets an HttpOnly, SameSite=Strict cookie and leads to the page.
    let first = send(
        s.addr,
        format!(
            "GET /?token={} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n",
            s.token
        )
        .as_bytes(),
    );
    assert_eq!(first.status, 303);
    let set = first.header("set-cookie").unwrap();
    assert!(
        set.contains("HttpOnly") && set.contains("SameSite=Strict"),
        "{set}"
    );
    assert!(set.starts_with(&format!("edrill-token-{}=", s.addr.port())));
    let page = send(
        s.addr,
        format!("GET / HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n{cookie}\r\n").as_bytes(),
    );
    assert_eq!(page.status, 200);
    assert!(page.body.contains("<script src=\"/app.js\""));
    assert!(!page.body.contains("http://") && !page.body.contains("https://"));
    // Without the token, the page says where to find it and holds nothing else.
    let none = send(
        s.addr,
        format!("GET / HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n").as_bytes(),
    );
    assert_eq!(none.status, 401);
    assert!(none.body.contains("edrill") && !none.body.contains("app.js"));
    // DNS rebinding: another name for 127.0.0.1, even with the token.
    for h in ["evil.example:80", "127.0.0.1:1", "localhost", ""] {
        let a = send(
            s.addr,
            format!(
                "GET /api/files HTTP/1.1\r\nHost: {h}\r\nConnection: close\r\nX-Edrill-Token: {}\r\n\r\n",
                s.token
            )
            .as_bytes(),
        );
        assert_eq!((a.status, a.refusal().as_str()), (403, "host"), "{h}");
    }
    // A page of another site posting: refused by its Origin or its Sec-Fetch-Site.
    let body = serde_json::json!({"scenario": crossing()}).to_string();
    for header in [
        ("Origin", "http://evil.example"),
        ("Origin", "http://127.0.0.1:1"),
        ("Sec-Fetch-Site", "cross-site"),
        ("Sec-Fetch-Site", "same-site"),
    ] {
        let a = s.request(
            "POST",
            "/api/plan",
            &[("Content-Type", "application/json"), header],
            &body,
        );
        assert_eq!(
            (a.status, a.refusal().as_str()),
            (403, "origin"),
            "{header:?}"
        );
    }
    let own = format!("http://{host}");
    let a = s.request(
        "POST",
        "/api/plan",
        &[("Content-Type", "application/json"), ("Origin", &own)],
        &body,
    );
    assert_eq!(a.status, 200, "{}", a.body);
}

#[test]
fn malformed_huge_and_hostile_requests_get_clear_refusals() {
    let s = start(Limits {
        body_bytes: 64 * 1024,
        ..quick()
    });
    let post =
        |body: &str, ctype: &str| s.request("POST", "/api/check", &[("Content-Type", ctype)], body);
    let a = post("{not json", "application/json");
    assert_eq!((a.status, a.refusal().as_str()), (400, "request"));
    let a = post("{}", "application/json");
    assert_eq!(a.status, 422, "missing field: {}", a.body);
    assert!(
        a.json()["error"]["message"]
            .as_str()
            .unwrap()
            .contains("scenario")
    );
    let a = post(r#"{"scenario": "", "extra": 1}"#, "application/json");
    assert!(
        a.json()["error"]["message"]
            .as_str()
            .unwrap()
            .contains("extra")
    );
    let a = post(r#"{"scenario": "x"}"#, "text/plain");
    assert_eq!(a.status, 415);
    let huge = serde_json::json!({"scenario": "#".repeat(100_000)}).to_string();
    let a = post(&huge, "application/json");
    assert_eq!((a.status, a.refusal().as_str()), (413, "request"));
    // A bad unit: located at its line, column and field.
    let bad = crossing().replace("depth = \"4 m\"", "depth = \"4 furlong\"");
    let a = s.post(
        "/api/check",
        &serde_json::json!({"scenario": bad, "name": "crossing.toml"}),
    );
    let e = &a.json()["error"];
    assert_eq!(a.status, 422);
    assert_eq!(
        (e["kind"].as_str(), e["file"].as_str(), e["field"].as_str()),
        (
            Some("scenario"),
            Some("crossing.toml"),
            Some("bore.design.depth")
        )
    );
    assert!(e["line"].as_u64().unwrap() > 1 && e["column"].as_u64().unwrap() > 1);
    assert!(e["message"].as_str().unwrap().contains("furlong"));
    // Options: unknown ones refused, none given to a command that takes none.
    let a = s.post(
        "/api/battery",
        &serde_json::json!({"scenario": crossing(), "options": {"meanload": "1 kW"}}),
    );
    assert_eq!((a.status, a.refusal().as_str()), (422, "invalid"));
    let a = s.post(
        "/api/plan",
        &serde_json::json!({"scenario": crossing(), "options": {"x": 1}}),
    );
    assert_eq!((a.status, a.refusal().as_str()), (422, "invalid"));
    let a = s.post("/api/nonsense", &serde_json::json!({"scenario": ""}));
    assert_eq!(a.status, 404);
    assert!(a.body.contains("check, run, plan"));
    // A header the HTTP parser refuses, a request line of garbage: answered, no panic.
    let a = send(s.addr, b"GARBAGE\r\n\r\n");
    assert!(a.status >= 400);
    let a = send(
        s.addr,
        format!(
            "POST /api/check HTTP/1.1\r\nHost: {}\r\nX-Edrill-Token: {}\r\nX-Edrill-Job: a/b\r\n\
             Content-Type: application/json\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{{}}",
            s.host(),
            s.token
        )
        .as_bytes(),
    );
    assert_eq!((a.status, a.refusal().as_str()), (400, "request"));
    // Still serving.
    assert_eq!(s.request("GET", "/api/files", &[], "").status, 200);
}

#[cfg(unix)]
#[test]
fn no_file_outside_the_folder_is_reached() {
    let s = start(quick());
    let outside = tempfile::tempdir().unwrap();
    std::fs::write(outside.path().join("secret.toml"), "name = \"secret\"\n").unwrap();
    std::fs::write(
        outside.path().join("survey.csv"),
        "md,inclination,azimuth\n",
    )
    .unwrap();
    std::os::unix::fs::symlink(outside.path().join("secret.toml"), s.path("link.toml")).unwrap();
    for name in [
        "..%2Fsecret.toml",
        "%2Fetc%2Fpasswd",
        ".hidden.toml",
        "crossing.csv",
        "a%5Cb.toml",
        "link.toml",
    ] {
        let a = s.request("GET", &format!("/api/files/{name}"), &[], "");
        assert!(
            [400, 403].contains(&a.status) && a.refusal() == "file",
            "{name}: {} {}",
            a.status,
            a.body
        );
        let a = s.request("PUT", &format!("/api/files/{name}"), &[], crossing());
        assert!([400, 403].contains(&a.status), "{name}: {}", a.status);
    }
    // A path with a folder in it is no route at all.
    assert_eq!(
        s.request("GET", "/api/files/../../etc/passwd", &[], "")
            .status,
        404
    );
    let list = s.request("GET", "/api/files", &[], "").json();
    assert_eq!(list["files"], serde_json::json!(["crossing.toml"]));
    // A scenario naming a file outside: refused at its field, the file not read.
    let survey = |file: &Path| {
        format!(
            "{}\n",
            crossing().replace(
                "design = { entry_angle = \"12 deg\", exit_angle = \"10 deg\", depth = \"4 m\", length = \"200 m\", bend_radius = \"150 m\" }",
                &format!("survey = {{ file = {:?} }}", file.display().to_string())
            )
        )
    };
    let rel = PathBuf::from("..")
        .join(outside.path().file_name().unwrap())
        .join("survey.csv");
    for file in [outside.path().join("survey.csv"), rel] {
        let a = s.post("/api/plan", &serde_json::json!({"scenario": survey(&file)}));
        let e = &a.json()["error"];
        assert_eq!(a.status, 422, "{}", a.body);
        assert_eq!(e["field"].as_str(), Some("bore.survey.file"), "{}", a.body);
        assert!(
            e["message"]
                .as_str()
                .unwrap()
                .contains("outside the folder served")
        );
    }
    assert_eq!(
        std::fs::read_to_string(outside.path().join("secret.toml")).unwrap(),
        "name = \"secret\"\n"
    );
}

#[test]
fn saves_are_whole_kept_and_never_lost_unseen() {
    let s = start(quick());
    let opened = s.request("GET", "/api/files/crossing.toml", &[], "");
    assert_eq!(opened.status, 200);
    assert_eq!(opened.body, crossing());
    let version = opened.header("etag").unwrap().to_string();
    // An invalid scenario is not written.
    let bad = crossing().replace("\"4 m\"", "\"4 furlong\"");
    let a = s.request("PUT", "/api/files/crossing.toml", &[], &bad);
    assert_eq!((a.status, a.refusal().as_str()), (422, "scenario"));
    assert_eq!(
        std::fs::read_to_string(s.path("crossing.toml")).unwrap(),
        crossing()
    );
    // Two clients opened the same version; the first save wins, the second is told.
    let mine = crossing().replace("\"4 m\"", "\"5 m\"");
    let theirs = crossing().replace("\"4 m\"", "\"6 m\"");
    let a = s.request(
        "PUT",
        "/api/files/crossing.toml",
        &[("If-Match", &version)],
        &mine,
    );
    assert_eq!(a.status, 200, "{}", a.body);
    assert_eq!(a.json()["backup"], "crossing.toml.bak");
    let b = s.request(
        "PUT",
        "/api/files/crossing.toml",
        &[("If-Match", &version)],
        &theirs,
    );
    assert_eq!((b.status, b.refusal().as_str()), (412, "file"));
    assert_eq!(
        std::fs::read_to_string(s.path("crossing.toml")).unwrap(),
        mine
    );
    assert_eq!(
        std::fs::read_to_string(s.path("crossing.toml.bak")).unwrap(),
        crossing()
    );
    // A new file with If-None-Match: * only where none is.
    let a = s.request(
        "PUT",
        "/api/files/crossing.toml",
        &[("If-None-Match", "*")],
        &theirs,
    );
    assert_eq!(a.status, 412);
    let a = s.request(
        "PUT",
        "/api/files/road.toml",
        &[("If-None-Match", "*")],
        &theirs,
    );
    assert_eq!(a.status, 201);
    // Many clients saving at once, each over the version it read: exactly one wins.
    let version = s
        .request("GET", "/api/files/road.toml", &[], "")
        .header("etag")
        .unwrap()
        .to_string();
    let wins: usize = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..8)
            .map(|k| {
                let (s, version) = (&s, &version);
                scope.spawn(move || {
                    let text = crossing().replace("\"4 m\"", &format!("\"{}.5 m\"", k + 3));
                    let a = s.request(
                        "PUT",
                        "/api/files/road.toml",
                        &[("If-Match", version)],
                        &text,
                    );
                    assert!([200, 412].contains(&a.status), "{}", a.body);
                    usize::from(a.status == 200)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).sum()
    });
    assert_eq!(wins, 1);
    // No temporary file left behind.
    let names: Vec<String> = std::fs::read_dir(s.dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}

/// A long computation: the crossing's job with the dynamic string (a minute or more in a
/// test build), reporting its progress step by step.
fn long_body() -> String {
    let text = crossing().replace("string = \"quasi-static\"", "string = \"dynamic\"");
    assert!(text.contains("\"dynamic\""));
    serde_json::json!({ "scenario": text }).to_string()
}

fn wait_for_progress(s: &Running, id: &str) {
    let start = Instant::now();
    loop {
        let a = s.request("GET", &format!("/api/progress/{id}"), &[], "");
        if a.status == 200 && a.json()["fraction"].as_f64().unwrap() > 0.0 {
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no progress: {}",
            a.body
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_computation_stops_when_cancelled_when_its_client_goes_and_at_the_time_limit() {
    // One computation at a time, so a stopped one shows by the next being answered.
    let s = start(Limits {
        computations: 1,
        ..quick()
    });
    let body = long_body();
    let raw = format!(
        "POST /api/run HTTP/1.1\r\nHost: {}\r\nX-Edrill-Token: {}\r\nX-Edrill-Job: gone\r\n\
         Content-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        s.host(),
        s.token,
        body.len()
    );
    // The client goes: its computation is stopped and forgotten, its thread freed.
    let mut client = TcpStream::connect(s.addr).unwrap();
    client.write_all(raw.as_bytes()).unwrap();
    wait_for_progress(&s, "gone");
    drop(client);
    let start = Instant::now();
    while s.request("GET", "/api/progress/gone", &[], "").status != 404 {
        assert!(start.elapsed() < Duration::from_secs(10), "still running");
        std::thread::sleep(Duration::from_millis(20));
    }
    let plan = s.post("/api/plan", &serde_json::json!({"scenario": crossing()}));
    assert_eq!(plan.status, 200);
    // Cancelled by its id: its call answers `cancelled`.
    let cancelled = std::thread::scope(|scope| {
        let call = scope.spawn(|| {
            s.request(
                "POST",
                "/api/run",
                &[
                    ("Content-Type", "application/json"),
                    ("X-Edrill-Job", "mine"),
                ],
                &body,
            )
        });
        wait_for_progress(&s, "mine");
        let a = s.request("DELETE", "/api/progress/mine", &[], "");
        assert_eq!(a.status, 200, "{}", a.body);
        call.join().unwrap()
    });
    assert_eq!(
        (cancelled.status, cancelled.refusal().as_str()),
        (409, "cancelled")
    );
    assert_eq!(
        s.request("DELETE", "/api/progress/nobody", &[], "").status,
        404
    );
    // The time limit.
    let limited = start_limited();
    let a = limited.request(
        "POST",
        "/api/run",
        &[("Content-Type", "application/json")],
        &body,
    );
    assert_eq!((a.status, a.refusal().as_str()), (504, "timeout"));
}

fn start_limited() -> Running {
    start(Limits {
        compute_time: Duration::from_millis(200),
        ..quick()
    })
}

#[test]
fn many_clients_at_once_are_all_answered() {
    // 32 clients, 4 requests each: plans, checks, files, refusals; every answer whole and
    // right, and the server still serving after.
    let s = start(quick());
    let body = serde_json::json!({"scenario": crossing()});
    let reference = s.post("/api/plan", &body).json();
    std::thread::scope(|scope| {
        for k in 0..32 {
            let (s, body, reference) = (&s, &body, &reference);
            scope.spawn(move || {
                for j in 0..4 {
                    match (k + j) % 4 {
                        0 => assert_eq!(&s.post("/api/plan", body).json(), reference),
                        1 => assert_eq!(s.post("/api/check", body).status, 200),
                        2 => assert_eq!(s.request("GET", "/api/files", &[], "").status, 200),
                        _ => assert_eq!(s.post("/api/check", &serde_json::json!({})).status, 422),
                    }
                }
            });
        }
    });
    assert_eq!(s.request("GET", "/api/catalogue", &[], "").status, 200);
}

#[test]
fn the_jobs_figures_are_the_reports_svg() {
    let s = start(quick());
    let body = serde_json::json!({"scenario": crossing()});
    for name in ["power", "soc"] {
        let a = s.post(&format!("/api/figure/{name}"), &body);
        assert_eq!(a.status, 200, "{name}: {}", a.body);
        assert_eq!(a.header("content-type"), Some("image/svg+xml"));
        assert!(
            a.body.starts_with("<svg") && a.body.contains("<text"),
            "{name}"
        );
    }
    assert_eq!(s.post("/api/figure/torque", &body).status, 404);
}

/// Calls that wait for a slot and are dropped (their clients gone, as a page aborts its last
/// recompute) leave no trace: after 10 such with room for 2 waiting, the next call still waits
/// for its slot and is answered.
#[test]
fn calls_dropped_while_waiting_free_their_place() {
    let s = start(Limits {
        computations: 1,
        waiting: 2,
        ..quick()
    });
    let body = long_body();
    let raw = |job: &str| {
        format!(
            "POST /api/run HTTP/1.1\r\nHost: {}\r\nX-Edrill-Token: {}\r\nX-Edrill-Job: {job}\r\n\
             Content-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            s.host(),
            s.token,
            body.len()
        )
    };
    let mut busy = TcpStream::connect(s.addr).unwrap();
    busy.write_all(raw("busy").as_bytes()).unwrap();
    wait_for_progress(&s, "busy");
    for k in 0..10 {
        let mut waiter = TcpStream::connect(s.addr).unwrap();
        waiter.write_all(raw(&format!("w{k}")).as_bytes()).unwrap();
        std::thread::sleep(Duration::from_millis(30));
        drop(waiter);
        std::thread::sleep(Duration::from_millis(30));
    }
    // The slot is still taken: a plan waits for it, and is answered once the job is stopped.
    let plan = std::thread::scope(|scope| {
        let call =
            scope.spawn(|| s.post("/api/plan", &serde_json::json!({"scenario": crossing()})));
        std::thread::sleep(Duration::from_millis(200));
        assert_eq!(
            s.request("DELETE", "/api/progress/busy", &[], "").status,
            200
        );
        call.join().unwrap()
    });
    assert_eq!(plan.status, 200, "{}", plan.body);
    drop(busy);
}
