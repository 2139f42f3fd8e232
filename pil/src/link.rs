//! HILP messages over a byte stream: each message one [`pil_frame`] frame.

use std::io::{self, ErrorKind, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use hilp::Link;
use pil_frame::{Decoder, BOOT_MAGIC};

/// A byte stream with a read timeout: a serial device or a TCP socket.
pub trait Port: Read + Write + Send {
    /// The longest a `read` may wait from now on (> 0).
    fn set_read_timeout(&mut self, timeout: Duration) -> io::Result<()>;
}

impl Port for TcpStream {
    fn set_read_timeout(&mut self, timeout: Duration) -> io::Result<()> {
        TcpStream::set_read_timeout(self, Some(timeout.max(Duration::from_micros(1))))
    }
}

impl Port for Box<dyn serialport::SerialPort> {
    fn set_read_timeout(&mut self, timeout: Duration) -> io::Result<()> {
        self.set_timeout(timeout.max(Duration::from_micros(1)))
            .map_err(io::Error::from)
    }
}

fn closed() -> io::Error {
    io::Error::new(ErrorKind::UnexpectedEof, "the other end closed the line")
}

/// Bytes read from the port at a time.
const READ_CHUNK: usize = 4096;

/// A [`Link`] over a [`Port`]: frames out, frames in. Before the first HILP message of the
/// session, bytes that make no frame (a frame cut by connecting mid-way) are skipped and a boot
/// announcement is shown; after it, either ends the run (see [`Link::receive`]).
pub struct StreamLink {
    port: Box<dyn Port>,
    /// Names the unit and its endpoint in notes.
    label: String,
    decoder: Box<Decoder>,
    frame: Vec<u8>,
    received: Box<[u8]>,
    received_at: usize,
    received_len: usize,
    in_session: bool,
    boot: Option<String>,
    skipped_before_session: u64,
}

impl StreamLink {
    pub fn new(port: Box<dyn Port>, label: String) -> StreamLink {
        StreamLink {
            port,
            label,
            decoder: Box::new(Decoder::new()),
            frame: Vec::with_capacity(pil_frame::encoded_len(pil_frame::MAX_PAYLOAD)),
            received: vec![0; READ_CHUNK].into_boxed_slice(),
            received_at: 0,
            received_len: 0,
            in_session: false,
            boot: None,
            skipped_before_session: 0,
        }
    }

    /// The last boot announcement of the board, if one came.
    pub fn boot_announcement(&self) -> Option<&str> {
        self.boot.as_deref()
    }

    /// Frames that failed their check before the session's first message (skipped).
    pub fn skipped_before_session(&self) -> u64 {
        self.skipped_before_session
    }

    /// The next complete frame from the bytes already read, into `buffer`.
    fn next_frame(&mut self, buffer: &mut [u8]) -> io::Result<Option<usize>> {
        while self.received_at < self.received_len {
            let byte = self.received[self.received_at];
            self.received_at += 1;
            match self.decoder.push(byte) {
                None => {}
                Some(Err(e)) if self.in_session => {
                    return Err(io::Error::new(
                        ErrorKind::InvalidData,
                        format!("received {e}"),
                    ))
                }
                Some(Err(_)) => self.skipped_before_session += 1,
                Some(Ok(n)) => {
                    let payload = self.decoder.payload();
                    if let Some(text) = payload.strip_prefix(&BOOT_MAGIC[..]) {
                        let text = String::from_utf8_lossy(text).into_owned();
                        if self.in_session {
                            return Err(io::Error::new(
                                ErrorKind::ConnectionReset,
                                format!(
                                    "the board restarted during the session; it announced: {text}"
                                ),
                            ));
                        }
                        eprintln!("note: {}: {text}", self.label);
                        self.boot = Some(text);
                        continue;
                    }
                    // One byte more than a message may be, as for a datagram: an overlong one shows.
                    let n = n.min(buffer.len());
                    buffer[..n].copy_from_slice(&payload[..n]);
                    self.in_session = true;
                    return Ok(Some(n));
                }
            }
        }
        Ok(None)
    }
}

impl Link for StreamLink {
    fn send(&mut self, datagram: &[u8]) -> io::Result<()> {
        self.frame.resize(pil_frame::encoded_len(datagram.len()), 0);
        let n = pil_frame::encode(datagram, &mut self.frame).ok_or_else(|| {
            io::Error::new(ErrorKind::InvalidInput, "a message longer than a frame")
        })?;
        self.port.write_all(&self.frame[..n])?;
        self.port.flush()
    }

    fn receive(&mut self, buffer: &mut [u8], timeout: Duration) -> io::Result<Option<usize>> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(n) = self.next_frame(buffer)? {
                return Ok(Some(n));
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(None);
            }
            self.port.set_read_timeout(deadline - now)?;
            match self.port.read(&mut self.received) {
                // A closed socket reads 0 bytes; a hung-up terminal fails with BrokenPipe.
                Ok(0) => return Err(closed()),
                Err(e) if e.kind() == ErrorKind::BrokenPipe => return Err(closed()),
                Ok(n) => {
                    self.received_at = 0;
                    self.received_len = n;
                }
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                    return Ok(None)
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }
}
