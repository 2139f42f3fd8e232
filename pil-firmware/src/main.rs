//! PIL firmware: the AUV controller of `auv` (BSTSMC or ABSTSMC, built `no_std`) on a Cortex-M7, as a
//! HILP peer (docs/src/hil-protocol.md) over a serial line in COBS frames with a CRC-32 (`pil-frame`).
//! The master reaches it as a unit `[units.NAME.serial]` (crate `pil`); docs/src/pil.md tells all.
//!
//! The main loop polls the port, one byte at a time, into the frame decoder; a complete HILP
//! request is served by [`peer::Peer`] and answered at once; the controller's advance over the step
//! runs after the reply is on its way (mode 1, design.md §4). Nothing blocks but the transmitter.
//! The heap is a fixed 8 KiB that only error messages of `auv` use; the stack's depth is measured
//! by painting ([`stack`]).

#![no_std]
#![no_main]

mod board;
mod peer;
mod stack;

use core::alloc::{GlobalAlloc, Layout};
use core::fmt::Write;
use core::mem::MaybeUninit;
use core::sync::atomic::{AtomicUsize, Ordering};

use cortex_m_rt::entry;
use embedded_alloc::LlffHeap;
use pil_frame::{Decoder, BOOT_MAGIC, MAX_ENCODED};

use board::mps2::Mps2An500 as ThisBoard;
use board::Board;
use peer::{Answer, ErrorText, Measured, Peer};

const HEAP_BYTES: usize = 8 * 1024;

/// The bounded heap, and the most of it ever in use.
struct PeakHeap {
    heap: LlffHeap,
    peak: AtomicUsize,
}

// SAFETY: every call goes to LlffHeap, a GlobalAlloc; the peak is only bookkeeping.
unsafe impl GlobalAlloc for PeakHeap {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract for `alloc` is passed on unchanged.
        let p = unsafe { self.heap.alloc(layout) };
        self.peak.fetch_max(self.heap.used(), Ordering::Relaxed);
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` above with this layout (the caller's contract).
        unsafe { self.heap.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static HEAP: PeakHeap = PeakHeap {
    heap: LlffHeap::empty(),
    peak: AtomicUsize::new(0),
};

/// Iterations of the calibration loop, 3 instructions each (subs, cmp folded, bne: see `calibrate`).
const CALIBRATION_LOOPS: u32 = 100_000;

/// Ticks of a loop of exactly 3 × [`CALIBRATION_LOOPS`] instructions: what a tick is worth on this
/// board (under QEMU `-icount shift=0`, instructions per tick).
fn calibrate() -> u32 {
    let start = ThisBoard::ticks();
    // SAFETY: a counting loop on a scratch register; no memory is touched.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {n}, {n}, #1",
            "nop",
            "bne 2b",
            n = inout(reg) CALIBRATION_LOOPS => _,
            options(nomem, nostack),
        );
    }
    board::elapsed(start, ThisBoard::ticks(), ThisBoard::TICK_BITS)
}

/// Sends `payload` as one frame.
fn send(board: &mut ThisBoard, payload: &[u8], frame: &mut [u8]) {
    if let Some(n) = pil_frame::encode(payload, frame) {
        for &b in &frame[..n] {
            board.write_byte(b);
        }
    }
}

#[entry]
fn main() -> ! {
    let mut gauge = stack::StackGauge::paint();
    {
        static mut HEAP_MEMORY: [MaybeUninit<u8>; HEAP_BYTES] = [MaybeUninit::uninit(); HEAP_BYTES];
        // SAFETY: runs once, before any allocation; the memory is used by the heap only.
        unsafe {
            HEAP.heap
                .init(core::ptr::addr_of_mut!(HEAP_MEMORY) as usize, HEAP_BYTES)
        }
    }
    let core = cortex_m::Peripherals::take().expect("the core peripherals, taken once");
    let mut board = ThisBoard::new(core.SYST);
    let per_calibration = calibrate();

    static mut PEER: Peer = Peer::new();
    static mut DECODER: Decoder = Decoder::new();
    static mut FRAME: [u8; MAX_ENCODED + 1] = [0; MAX_ENCODED + 1];
    // SAFETY: `main` runs once and never returns, so these are the only references to the buffers
    // (static to keep 13 KB off the measured stack).
    let (peer, decoder, frame) = unsafe {
        (
            &mut *core::ptr::addr_of_mut!(PEER),
            &mut *core::ptr::addr_of_mut!(DECODER),
            &mut *core::ptr::addr_of_mut!(FRAME),
        )
    };

    let mut banner = ErrorText::default();
    let _ = banner.write_str("BOOT");
    let _ = write!(banner, "pil-firmware {} ", env!("CARGO_PKG_VERSION"));
    let _ = board.describe(&mut banner);
    let _ = write!(
        banner,
        "; calibration: {} instructions = {per_calibration} ticks; stack {} bytes free",
        3 * CALIBRATION_LOOPS,
        gauge.free()
    );
    send(&mut board, banner.as_str().as_bytes(), frame);
    ThisBoard::report(&banner.as_str()[BOOT_MAGIC.len()..]);

    let mut measured = Measured::default();
    let mut rejected: u32 = 0;
    loop {
        let Some(byte) = board.read_byte() else {
            board.wait_for_byte();
            continue;
        };
        match decoder.push(byte) {
            None => continue,
            Some(Err(_)) => {
                rejected += 1;
                continue;
            }
            Some(Ok(_)) => {}
        }
        let mut pending = None;
        measured.stack_high_water = gauge.high_water();
        let message = decoder.payload();
        let terminating = message.len() >= 8 && message[6] == 5 && message[7] == 0;
        let answer = peer.handle(
            message,
            &mut measured,
            &mut pending,
            &ThisBoard::ticks,
            ThisBoard::TICK_BITS,
        );
        if let Answer::Reply(n) = answer {
            send(&mut board, &peer.reply()[..n], frame);
        }
        if let Some(pending) = pending {
            let started = ThisBoard::ticks();
            peer.advance(pending);
            measured.advance_ticks =
                board::elapsed(started, ThisBoard::ticks(), ThisBoard::TICK_BITS);
        }
        if terminating && !peer.in_session() {
            let mut line = ErrorText::default();
            let mean = measured.sum_step_ticks / u64::from(measured.steps.max(1));
            let _ = write!(
                line,
                "session over: {} steps, ticks per step mean {mean}, max {}; stack high water {} bytes; \
                 heap peak {} of {HEAP_BYTES} bytes; {} frames rejected, {} messages discarded",
                measured.steps,
                measured.worst_step_ticks,
                gauge.high_water(),
                HEAP.peak.load(Ordering::Relaxed),
                rejected,
                peer.discarded
            );
            ThisBoard::report(line.as_str());
        }
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    let mut line = ErrorText::default();
    let _ = write!(line, "panic: {info}");
    ThisBoard::report(line.as_str());
    ThisBoard::fail()
}
