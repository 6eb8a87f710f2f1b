//! What a request knows of its TCP connection: the socket, so that a WebSocket upgrade can give that
//! connection a small kernel send buffer. A stalled page's backlog then stays in our bounded queue
//! (where it is dropped and reported) instead of megabytes of kernel memory per page, while plain HTTP
//! (the app, 20 MB of models) keeps the kernel's autotuned buffer and loopback speed.

use std::net::SocketAddr;
use std::os::fd::{AsRawFd, BorrowedFd, RawFd};

use axum::extract::connect_info::Connected;
use axum::serve::{IncomingStream, Listener};
use tokio::net::{TcpListener, TcpStream};

/// Kernel send buffer of a WebSocket connection (Linux doubles it): about a second of both boards'
/// samples.
const WEBSOCKET_SEND_BUFFER_BYTES: usize = 32 * 1024;

/// The server's listener: axum's `TcpListener` accept loop, with `TCP_NODELAY` on every connection
/// (samples are small and latency matters: no Nagle delay).
pub struct NoDelayListener(pub TcpListener);

impl Listener for NoDelayListener {
    type Io = TcpStream;
    type Addr = SocketAddr;

    async fn accept(&mut self) -> (TcpStream, SocketAddr) {
        let (stream, address) = Listener::accept(&mut self.0).await;
        if let Err(error) = stream.set_nodelay(true) {
            tracing::debug!(%error, "could not set TCP_NODELAY");
        }
        (stream, address)
    }

    fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.0.local_addr()
    }
}

/// The connection a request came on (axum's connect info).
#[derive(Debug, Clone, Copy)]
pub struct Connection {
    socket: RawFd,
}

impl Connected<IncomingStream<'_, NoDelayListener>> for Connection {
    fn connect_info(stream: IncomingStream<'_, NoDelayListener>) -> Self {
        Self {
            socket: stream.io().as_raw_fd(),
        }
    }
}

impl Connection {
    /// Shrinks the connection's send buffer, for a WebSocket (best effort: a failure only costs memory).
    pub fn use_websocket_send_buffer(self) {
        // SAFETY: `socket` is the descriptor of the TCP connection this request arrived on. Handlers run
        // inside that connection's task, which owns the stream and closes it only after the request is
        // answered, so the descriptor is open, and still this connection's, for this call.
        let socket = unsafe { BorrowedFd::borrow_raw(self.socket) };
        if let Err(error) = socket2::SockRef::from(&socket).set_send_buffer_size(WEBSOCKET_SEND_BUFFER_BYTES)
        {
            tracing::debug!(%error, "could not shrink a WebSocket's send buffer");
        }
    }
}
