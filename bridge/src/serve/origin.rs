//! Which pages may open `/ws`: the page's own origin, `--allow-origin`s, and non-browser clients.
//!
//! A browser always sends `Origin` on a WebSocket upgrade, so checking it stops another site open in
//! the same browser from reading the sensors. Clients without `Origin` (scripts, tools) are accepted.

use std::net::SocketAddr;

use anyhow::{Result, bail};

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
