//! A recorder on a thread of its own: the run hands over blocks of rows and goes on stepping while
//! the thread formats and writes them. Formatting a paper run's CSV (1.2 M shortest round-trip
//! floats) takes longer than the closed loop itself; with a second core it now overlaps the loop,
//! and a paced run (`--realtime`) keeps it off its deadline path.
//!
//! Rows travel in blocks of [`ROWS_PER_BLOCK`] through a bounded channel ([`BLOCKS_IN_FLIGHT`]); the
//! thread sends each block back emptied, so a long run allocates no more blocks than are in flight.
//! A write error ends the thread; the next `sample` or `finish` returns it.

use std::io;
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::JoinHandle;

use super::Recorder;

/// Rows per block handed to the writer thread.
pub const ROWS_PER_BLOCK: usize = 256;
/// Blocks that may wait for the writer before `sample` blocks (back-pressure, bounded memory).
pub const BLOCKS_IN_FLIGHT: usize = 8;

enum Message {
    Begin(Vec<String>),
    /// `rows` rows of `time, values…`, one after the other.
    Rows(Vec<f64>),
}

/// Runs a [`Recorder`] on its own thread (see the module documentation).
pub struct BackgroundRecorder<R: Recorder + Send + 'static> {
    /// 1 + the number of columns (the time comes first), known from `begin`.
    width: usize,
    block: Vec<f64>,
    to_writer: Option<SyncSender<Message>>,
    emptied: Receiver<Vec<f64>>,
    writer: Option<JoinHandle<(R, io::Result<()>)>>,
    /// The writer's outcome once it has been joined.
    outcome: Option<(R, io::Result<()>)>,
}

fn writer_loop<R: Recorder>(
    inner: &mut R,
    messages: Receiver<Message>,
    emptied: SyncSender<Vec<f64>>,
) -> io::Result<()> {
    let mut width = 1;
    for message in messages {
        match message {
            Message::Begin(columns) => {
                width = columns.len() + 1;
                inner.begin(&columns)?;
            }
            Message::Rows(mut block) => {
                for row in block.chunks_exact(width) {
                    inner.sample(row[0], &row[1..])?;
                }
                block.clear();
                // The run may have finished and stopped taking blocks back: nothing to do then.
                let _ = emptied.try_send(block);
            }
        }
    }
    inner.finish()
}

impl<R: Recorder + Send + 'static> BackgroundRecorder<R> {
    /// Starts the writer thread for `inner`.
    pub fn new(mut inner: R) -> io::Result<Self> {
        let (to_writer, messages) = mpsc::sync_channel(BLOCKS_IN_FLIGHT);
        let (give_back, emptied) = mpsc::sync_channel(BLOCKS_IN_FLIGHT + 2);
        let writer = std::thread::Builder::new()
            .name("csv writer".into())
            .spawn(move || {
                let outcome = writer_loop(&mut inner, messages, give_back);
                (inner, outcome)
            })?;
        Ok(BackgroundRecorder {
            width: 1,
            block: Vec::new(),
            to_writer: Some(to_writer),
            emptied,
            writer: Some(writer),
            outcome: None,
        })
    }

    fn send(&mut self, message: Message) -> io::Result<()> {
        let sent = match &self.to_writer {
            Some(to_writer) => to_writer.send(message).is_ok(),
            None => false,
        };
        if sent {
            Ok(())
        } else {
            // The writer stopped: on an error of its own, or because the recording was finished.
            self.join();
            Err(self.writer_error())
        }
    }

    /// Ends the writer thread (after it has written everything sent) and keeps its outcome.
    fn join(&mut self) {
        self.to_writer = None;
        if let Some(writer) = self.writer.take() {
            self.outcome = Some(writer.join().unwrap_or_else(|panic| {
                std::panic::resume_unwind(panic);
            }));
        }
    }

    fn writer_error(&self) -> io::Error {
        match &self.outcome {
            Some((_, Err(e))) => io::Error::new(e.kind(), e.to_string()),
            _ => io::Error::other("the recording was already finished"),
        }
    }

    fn send_block(&mut self) -> io::Result<()> {
        if self.block.is_empty() {
            return Ok(());
        }
        let next = self
            .emptied
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(self.width * ROWS_PER_BLOCK));
        let full = std::mem::replace(&mut self.block, next);
        self.send(Message::Rows(full))
    }

    /// Finishes the recording if needed and gives the inner recorder back.
    pub fn into_inner(mut self) -> io::Result<R> {
        let finished = self.finish();
        let (inner, _) = self.outcome.take().expect("joined by finish");
        finished.map(|()| inner)
    }
}

impl<R: Recorder + Send + 'static> Recorder for BackgroundRecorder<R> {
    fn begin(&mut self, columns: &[String]) -> io::Result<()> {
        self.width = columns.len() + 1;
        self.block = Vec::with_capacity(self.width * ROWS_PER_BLOCK);
        self.send(Message::Begin(columns.to_vec()))
    }

    fn sample(&mut self, time: f64, values: &[f64]) -> io::Result<()> {
        self.block.push(time);
        self.block.extend_from_slice(values);
        if self.block.len() >= self.width * ROWS_PER_BLOCK {
            self.send_block()?;
        }
        Ok(())
    }

    /// Sends the last rows, waits until the thread has written and flushed everything, and returns
    /// the first error it met.
    fn finish(&mut self) -> io::Result<()> {
        if self.outcome.is_none() {
            let sent = self.send_block();
            self.join();
            sent?;
        }
        match &self.outcome {
            Some((_, Err(_))) => Err(self.writer_error()),
            _ => Ok(()),
        }
    }
}

impl<R: Recorder + Send + 'static> Drop for BackgroundRecorder<R> {
    fn drop(&mut self) {
        self.to_writer = None;
        if let Some(writer) = self.writer.take() {
            let _ = writer.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::CsvRecorder;
    use super::*;

    fn columns() -> Vec<String> {
        vec!["a.x".into(), "b.y".into(), "c".into()]
    }

    fn row(k: usize) -> (f64, [f64; 3]) {
        let t = k as f64 * 0.01;
        (t, [t.sin(), 1.0 / (k as f64 + 1.0), -(k as f64)])
    }

    /// The same bytes as a CsvRecorder on the calling thread, for a row count that fills several blocks
    /// and leaves a partial one, and for none at all.
    #[test]
    fn writes_what_the_direct_recorder_writes() {
        for rows in [0, 1, ROWS_PER_BLOCK, 5 * ROWS_PER_BLOCK + 17] {
            let mut direct = CsvRecorder::new(Vec::new());
            let mut background = BackgroundRecorder::new(CsvRecorder::new(Vec::new())).unwrap();
            for r in [&mut direct as &mut dyn Recorder, &mut background] {
                r.begin(&columns()).unwrap();
                for k in 0..rows {
                    let (t, v) = row(k);
                    r.sample(t, &v).unwrap();
                }
                r.finish().unwrap();
            }
            let expected = direct.into_inner().unwrap();
            let got = background.into_inner().unwrap().into_inner().unwrap();
            assert_eq!(
                String::from_utf8(got).unwrap(),
                String::from_utf8(expected).unwrap()
            );
        }
    }

    /// A sink that accepts `room` bytes, then fails.
    struct Full {
        room: usize,
        written: Vec<u8>,
    }

    impl io::Write for Full {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.written.len() + buf.len() > self.room {
                return Err(io::Error::new(io::ErrorKind::StorageFull, "disk full"));
            }
            self.written.extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    /// A write error on the thread reaches the run: at a later sample or at the latest at finish.
    #[test]
    fn a_write_error_is_returned_to_the_run() {
        let sink = Full {
            room: 100_000,
            written: Vec::new(),
        };
        let mut background = BackgroundRecorder::new(CsvRecorder::new(sink)).unwrap();
        background.begin(&columns()).unwrap();
        let mut first_error = None;
        for k in 0..200 * ROWS_PER_BLOCK {
            let (t, v) = row(k);
            if let Err(e) = background.sample(t, &v) {
                first_error = Some(e);
                break;
            }
        }
        let error = first_error
            .or_else(|| background.finish().err())
            .expect("an error");
        assert_eq!(error.kind(), io::ErrorKind::StorageFull, "{error}");
        assert!(error.to_string().contains("disk full"), "{error}");
        // finish keeps reporting it.
        assert!(background.finish().is_err());
    }
}
