//! Which `Host` a request may name: the guard against DNS rebinding. A page on an attacker's domain whose
//! name is made to resolve to 127.0.0.1 talks to the bridge as its own origin (so the `Origin` check
//! passes), but its requests carry the attacker's name in `Host`. Answered are only requests whose host is
//! a loopback name (`localhost`, `*.localhost`) or address, the listen address (any IP address when
//! listening on all of them: an address cannot be rebound), or a name given with `--allow-host`. The rule
//! covers every route: the app's files, `/ws` and the Foxglove upgrade. Requests with no `Host` (HTTP/1.0
//! tools) are answered: browsers always send it.

use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;

use anyhow::{Result, bail};
use axum::extract::{Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

#[derive(Debug)]
pub struct HostPolicy {
    listen: IpAddr,
    /// `--allow-host` names, lower case, without a trailing dot.
    names: Vec<String>,
}

impl HostPolicy {
    pub fn new(listen: SocketAddr, allowed: &[String]) -> Result<Self> {
        let mut names = Vec::new();
        for name in allowed {
            let host = name.trim().trim_end_matches('.').to_ascii_lowercase();
            if host.is_empty() || host.contains(['/', ':', ' ']) || !host.is_ascii() {
                bail!("--allow-host {name:?}: give a host name (e.g. cell4.lan), without scheme or port");
            }
            names.push(host);
        }
        Ok(Self {
            listen: listen.ip(),
            names,
        })
    }

    /// Whether a request with these headers is answered.
    pub fn allows(&self, headers: &HeaderMap) -> bool {
        let mut hosts = headers.get_all(header::HOST).iter();
        let (first, second) = (hosts.next(), hosts.next());
        match (first, second) {
            (None, _) => true,
            (Some(_), Some(_)) => false,
            (Some(value), None) => value
                .to_str()
                .ok()
                .and_then(host_name)
                .is_some_and(|host| self.allows_name(&host)),
        }
    }

    fn allows_name(&self, host: &str) -> bool {
        if let Ok(address) = host
            .trim_start_matches('[')
            .trim_end_matches(']')
            .parse::<IpAddr>()
        {
            return address.is_loopback() || address == self.listen || self.listen.is_unspecified();
        }
        host == "localhost" || host.ends_with(".localhost") || self.names.iter().any(|name| name == host)
    }
}

/// The host of a `Host` value (`name`, `name:port`, `[v6]:port`), lower case, without a trailing dot;
/// `None` when it is not one.
fn host_name(value: &str) -> Option<String> {
    let value = value.trim();
    let host = if value.starts_with('[') {
        let end = value.find(']')?;
        let rest = &value[end + 1..];
        if !(rest.is_empty() || rest.strip_prefix(':').is_some_and(is_port)) {
            return None;
        }
        &value[..=end]
    } else {
        match value.rsplit_once(':') {
            Some((host, port)) if is_port(port) => host,
            Some(_) => return None,
            None => value,
        }
    };
    let host = host.trim_end_matches('.');
    (!host.is_empty()).then(|| host.to_ascii_lowercase())
}

fn is_port(text: &str) -> bool {
    !text.is_empty() && text.len() <= 5 && text.bytes().all(|b| b.is_ascii_digit())
}

/// The middleware: 403 for a host that is not allowed.
pub async fn check(State(policy): State<Arc<HostPolicy>>, request: Request, next: Next) -> Response {
    if policy.allows(request.headers()) {
        return next.run(request).await;
    }
    tracing::warn!(host = ?request.headers().get(header::HOST), "refused a request for a foreign host name");
    (
        StatusCode::FORBIDDEN,
        "host not allowed (a DNS-rebinding guard); open the bridge by its address or localhost, or start it \
         with --allow-host NAME",
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    fn headers(hosts: &[&[u8]]) -> HeaderMap {
        let mut headers = HeaderMap::new();
        for host in hosts {
            headers.append(header::HOST, HeaderValue::from_bytes(host).unwrap());
        }
        headers
    }

    fn policy(listen: &str, names: &[&str]) -> HostPolicy {
        let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        HostPolicy::new(listen.parse().unwrap(), &names).unwrap()
    }

    #[test]
    fn loopback_names_and_addresses_are_answered() {
        let policy = policy("127.0.0.1:8080", &[]);
        for host in [
            "127.0.0.1:8080",
            "localhost:8080",
            "LOCALHOST",
            "app.localhost:8080",
            "[::1]:8080",
            "127.0.0.2",
        ] {
            assert!(policy.allows(&headers(&[host.as_bytes()])), "{host}");
        }
        assert!(policy.allows(&HeaderMap::new()), "no Host: not a browser");
    }

    #[test]
    fn other_names_are_refused_unless_allowed() {
        let policy = policy("127.0.0.1:8080", &["cell4.lan"]);
        for host in [
            "evil.example:8080",
            "evil.example",
            "localhost.evil.example",
            "192.168.1.9:8080",
            "cell4.lan:x",
        ] {
            assert!(!policy.allows(&headers(&[host.as_bytes()])), "{host}");
        }
        assert!(policy.allows(&headers(&[b"cell4.lan:8080"])));
        assert!(policy.allows(&headers(&[b"Cell4.LAN."])));
    }

    #[test]
    fn two_hosts_or_a_non_ascii_host_fail_closed() {
        let policy = policy("127.0.0.1:8080", &[]);
        assert!(!policy.allows(&headers(&[b"localhost:8080", b"evil.example"])));
        assert!(!policy.allows(&headers(&[b"localhost:8080", b"localhost:8080"])));
        assert!(!policy.allows(&headers(&["l\u{f6}calhost".as_bytes()])));
    }

    #[test]
    fn the_listen_address_and_any_address_when_listening_on_all() {
        let specific = policy("192.168.1.20:8080", &[]);
        assert!(specific.allows(&headers(&[b"192.168.1.20:8080"])));
        assert!(!specific.allows(&headers(&[b"10.0.0.3:8080"])));
        let all = policy("0.0.0.0:8080", &[]);
        assert!(all.allows(&headers(&[b"10.0.0.3:8080"])));
        assert!(!all.allows(&headers(&[b"evil.example:8080"])));
    }

    #[test]
    fn bad_allow_host_values_are_refused() {
        for bad in ["http://x", "x:80", "", "a b"] {
            assert!(
                HostPolicy::new("127.0.0.1:1".parse().unwrap(), &[bad.to_string()]).is_err(),
                "{bad}"
            );
        }
    }
}
