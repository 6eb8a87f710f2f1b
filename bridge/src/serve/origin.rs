//! Which pages may open `/ws`: the page's own origin, `--allow-origin`s, and non-browser clients.
//!
//! A browser always sends `Origin` on a WebSocket upgrade, so checking it stops another site open in
//! the same browser from reading the sensors. Clients without `Origin` (scripts, tools) are accepted. It
//! fails closed: an `Origin` that is not plain visible ASCII, or two `Origin` headers, are refused.

use std::net::SocketAddr;

use anyhow::{Result, bail};
use axum::http::{HeaderMap, header};

pub struct OriginPolicy {
    allowed: Vec<String>,
}

impl OriginPolicy {
    pub fn new(listen: SocketAddr, extra: &[String]) -> Result<Self> {
        let mut allowed = vec![format!("http://{listen}")];
        if listen.ip().is_loopback() {
            allowed.push(format!("http://localhost:{}", listen.port()));
        }
        for origin in extra {
            let origin = origin.trim_end_matches('/');
            if !(origin.starts_with("http://") || origin.starts_with("https://")) {
                bail!("--allow-origin {origin:?}: an origin looks like http://host:port");
            }
            allowed.push(origin.to_owned());
        }
        Ok(Self { allowed })
    }

    /// Whether a request with these headers may open a WebSocket.
    pub fn allows_request(&self, headers: &HeaderMap) -> bool {
        let mut origins = headers.get_all(header::ORIGIN).iter();
        match (origins.next(), origins.next()) {
            (None, _) => self.allows(None),
            (Some(_), Some(_)) => false,
            (Some(value), None) => value.to_str().is_ok_and(|origin| self.allows(Some(origin))),
        }
    }

    /// `origin` is the request's `Origin` header, `None` when it has none.
    pub fn allows(&self, origin: Option<&str>) -> bool {
        origin.is_none_or(|origin| self.allowed.iter().any(|allowed| allowed == origin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn policy(listen: &str, extra: &[&str]) -> OriginPolicy {
        let extra: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
        OriginPolicy::new(listen.parse().unwrap(), &extra).unwrap()
    }

    #[test]
    fn own_origin_and_localhost_alias_are_allowed() {
        let policy = policy("127.0.0.1:8080", &[]);
        assert!(policy.allows(Some("http://127.0.0.1:8080")));
        assert!(policy.allows(Some("http://localhost:8080")));
        assert!(!policy.allows(Some("http://localhost:9999")));
        assert!(!policy.allows(Some("http://evil.example")));
    }

    #[test]
    fn a_non_ascii_origin_or_two_origins_are_refused() {
        use axum::http::HeaderValue;
        let policy = policy("127.0.0.1:8080", &[]);
        let mut headers = HeaderMap::new();
        assert!(policy.allows_request(&headers));
        headers.insert(
            header::ORIGIN,
            HeaderValue::from_bytes("http://\u{e9}vil".as_bytes()).unwrap(),
        );
        assert!(!policy.allows_request(&headers));
        let mut two = HeaderMap::new();
        two.append(header::ORIGIN, HeaderValue::from_static("http://127.0.0.1:8080"));
        two.append(header::ORIGIN, HeaderValue::from_static("http://evil.example"));
        assert!(!policy.allows_request(&two));
        two.remove(header::ORIGIN);
        two.insert(header::ORIGIN, HeaderValue::from_static("http://127.0.0.1:8080"));
        assert!(policy.allows_request(&two));
    }

    #[test]
    fn no_origin_header_is_a_non_browser_client() {
        assert!(policy("127.0.0.1:8080", &[]).allows(None));
    }

    #[test]
    fn extra_origins_are_allowed_and_checked() {
        let policy = policy("0.0.0.0:8080", &["http://192.168.1.20:8080/"]);
        assert!(policy.allows(Some("http://192.168.1.20:8080")));
        assert!(!policy.allows(Some("http://localhost:8080")));
        assert!(OriginPolicy::new("127.0.0.1:1".parse().unwrap(), &["example.com".into()]).is_err());
    }
}
