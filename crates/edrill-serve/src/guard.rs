//! Who may call the server: the token, the Host and Origin checks, and the headers every
//! answer carries.
//!
//! - The token (24 random bytes from the operating system) comes in the printed URL once
//!   (`/?token=…`), which sets an HttpOnly, SameSite=Strict cookie of this port's own and
//!   leads to `/`; an API call carries the cookie, the `X-Edrill-Token` header or `?token=`.
//! - The Host header must name this server (`127.0.0.1`, `localhost` or `[::1]` and its port):
//!   a page of another site whose name was rebound to 127.0.0.1 sends its own name, and is
//!   refused. A server bound off loopback (`--bind`) takes any Host, the token still needed.
//! - A request that changes or computes (not GET) with an `Origin` or `Sec-Fetch-Site` of another
//!   site is refused (a cross-site form post carries no cookie of ours, but is refused first).
//! - Every answer says what the page may load: only its own script and style, nothing from
//!   elsewhere (`Content-Security-Policy`), never framed, no referrer, no sniffing.

use crate::State;
use crate::api::ApiError;
use axum::extract::{Request, State as Shared};
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Redirect, Response};
use std::sync::Arc;

/// The page's HTML.
const PAGE: &str = include_str!("../page/index.html");
/// The page's script.
const SCRIPT: &str = include_str!("../page/app.js");
/// The page's style sheet.
const STYLE: &str = include_str!("../page/app.css");

/// What the page may load and do: its own script, style and API; images as data.
const CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; \
                   connect-src 'self'; form-action 'none'; frame-ancestors 'none'; base-uri 'none'";

/// The header an API client may carry the token in.
pub const TOKEN_HEADER: &str = "x-edrill-token";

/// A new token: 24 bytes from the operating system's random source, as hex.
pub fn new_token() -> std::io::Result<String> {
    let mut bytes = [0u8; 24];
    getrandom::fill(&mut bytes).map_err(std::io::Error::other)?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// The cookie's name, of this port's own (a browser shares cookies across a host's ports).
pub fn cookie_name(port: u16) -> String {
    format!("edrill-token-{port}")
}

/// Equal, in a time that does not depend on where they differ.
fn same(a: &str, b: &str) -> bool {
    a.len() == b.len()
        && a.bytes()
            .zip(b.bytes())
            .fold(0u8, |acc, (x, y)| acc | (x ^ y))
            == 0
}

/// The token a request carries, in its query, header or cookie.
fn tokens<'a>(headers: &'a HeaderMap, query: Option<&'a str>, port: u16) -> Vec<&'a str> {
    let mut found = Vec::new();
    if let Some(q) = query {
        found.extend(q.split('&').filter_map(|kv| kv.strip_prefix("token=")));
    }
    if let Some(v) = headers.get(TOKEN_HEADER).and_then(|v| v.to_str().ok()) {
        found.push(v.trim());
    }
    let name = cookie_name(port);
    for cookies in headers.get_all(header::COOKIE) {
        if let Ok(cookies) = cookies.to_str() {
            found.extend(cookies.split(';').filter_map(|c| {
                let (k, v) = c.trim().split_once('=')?;
                (k == name).then_some(v)
            }));
        }
    }
    found
}

/// Whether `host` (a Host header) names this server.
pub fn host_allowed(host: &str, port: u16, loopback: bool) -> bool {
    if !loopback {
        return true;
    }
    ["127.0.0.1", "localhost", "[::1]"]
        .iter()
        .any(|name| host == format!("{name}:{port}"))
}

/// Whether an `Origin` header names this server as reached at `host`.
fn origin_allowed(origin: &str, host: &str) -> bool {
    origin == format!("http://{host}")
}

/// Refuses what the module's doc says, and adds the security headers to every answer.
pub async fn check(Shared(state): Shared<Arc<State>>, request: Request, next: Next) -> Response {
    let mut response = match refusal(&state, &request) {
        Some(refused) => refused.into_response(),
        None => next.run(request).await,
    };
    let headers = response.headers_mut();
    for (name, value) in [
        (header::CONTENT_SECURITY_POLICY, CSP),
        (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        (header::X_FRAME_OPTIONS, "DENY"),
        (header::REFERRER_POLICY, "no-referrer"),
        (header::CACHE_CONTROL, "no-store"),
    ] {
        headers.insert(name, HeaderValue::from_static(value));
    }
    response
}

/// Why `request` is refused, if it is.
fn refusal(state: &State, request: &Request) -> Option<ApiError> {
    let headers = request.headers();
    let host = headers
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .unwrap_or("");
    if !host_allowed(host, state.port, state.loopback) {
        return Some(ApiError::new(
            StatusCode::FORBIDDEN,
            "host",
            format!(
                "Host {host:?} is not this server: open http://127.0.0.1:{}/ as `edrill serve` printed it",
                state.port
            ),
        ));
    }
    let path = request.uri().path();
    let reads = matches!(*request.method(), Method::GET | Method::HEAD);
    if !reads {
        let cross_site = headers
            .get("sec-fetch-site")
            .and_then(|v| v.to_str().ok())
            .is_some_and(|s| s == "cross-site" || s == "same-site");
        let foreign = headers
            .get(header::ORIGIN)
            .and_then(|v| v.to_str().ok())
            .is_some_and(|o| !origin_allowed(o, host));
        if cross_site || foreign {
            return Some(ApiError::new(
                StatusCode::FORBIDDEN,
                "origin",
                "a request from another site's page is refused".to_string(),
            ));
        }
    }
    let public = matches!(path, "/" | "/app.js" | "/app.css");
    let carried = tokens(headers, request.uri().query(), state.port);
    if !public && !carried.iter().any(|t| same(t, &state.token)) {
        return Some(ApiError::new(
            StatusCode::FORBIDDEN,
            "token",
            if carried.is_empty() {
                "no token: open the URL `edrill serve` printed (it carries the token), or send \
                 it in the X-Edrill-Token header"
                    .to_string()
            } else {
                "wrong token: the server was restarted? Open the URL it printed last".to_string()
            },
        ));
    }
    None
}

/// `/`: with `?token=` right, sets the cookie and leads to `/`; with the cookie, the page;
/// without either, a page that says where to find the URL.
pub async fn page(Shared(state): Shared<Arc<State>>, request: Request) -> Response {
    let headers = request.headers();
    let query = request.uri().query();
    let carried = tokens(headers, query, state.port);
    if !carried.iter().any(|t| same(t, &state.token)) {
        let status = if carried.is_empty() {
            StatusCode::UNAUTHORIZED
        } else {
            StatusCode::FORBIDDEN
        };
        return (
            status,
            [(header::CONTENT_TYPE, "text/html; charset=utf-8")],
            "<!doctype html><title>edrill planner</title><p>Open the URL that <code>edrill \
             serve</code> printed: it carries the token this page needs.</p>",
        )
            .into_response();
    }
    if query.is_some_and(|q| q.contains("token=")) {
        let cookie = format!(
            "{}={}; Path=/; HttpOnly; SameSite=Strict",
            cookie_name(state.port),
            state.token
        );
        let mut response = Redirect::to("/").into_response();
        if let Ok(v) = HeaderValue::from_str(&cookie) {
            response.headers_mut().insert(header::SET_COOKIE, v);
        }
        return response;
    }
    ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], PAGE).into_response()
}

/// The page's script.
pub async fn script() -> Response {
    (
        [(header::CONTENT_TYPE, "text/javascript; charset=utf-8")],
        SCRIPT,
    )
        .into_response()
}

/// The page's style sheet.
pub async fn style() -> Response {
    ([(header::CONTENT_TYPE, "text/css; charset=utf-8")], STYLE).into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_this_servers_names_pass_on_loopback() {
        assert!(host_allowed("127.0.0.1:8123", 8123, true));
        assert!(host_allowed("localhost:8123", 8123, true));
        assert!(host_allowed("[::1]:8123", 8123, true));
        assert!(!host_allowed("127.0.0.1:8124", 8123, true));
        assert!(!host_allowed("evil.example:8123", 8123, true));
        assert!(!host_allowed("127.0.0.1", 8123, true));
        assert!(!host_allowed("", 8123, true));
        assert!(host_allowed("rig-office:8123", 8123, false));
    }

    #[test]
    fn tokens_are_48_hex_digits_and_differ() {
        let (a, b) = (new_token().unwrap(), new_token().unwrap());
        assert_eq!(a.len(), 48);
        assert!(a.chars().all(|c| c.is_ascii_hexdigit()));
        assert_ne!(a, b);
        assert!(same(&a, &a.clone()));
        assert!(!same(&a, &b));
        assert!(!same(&a, &a[..47]));
    }

    #[test]
    fn the_token_is_found_in_query_header_and_this_ports_cookie_only() {
        let mut h = HeaderMap::new();
        h.insert(TOKEN_HEADER, HeaderValue::from_static("abc"));
        h.insert(
            header::COOKIE,
            HeaderValue::from_static("edrill-token-9=other; edrill-token-8=mine"),
        );
        assert_eq!(tokens(&h, Some("x=1&token=q"), 8), ["q", "abc", "mine"]);
        assert_eq!(tokens(&h, None, 7), ["abc"]);
    }
}
