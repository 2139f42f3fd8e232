//! What the firmware needs of a board: a byte-stream port to the master, a free-running counter to
//! time the controller with, and somewhere to report to a developer. One file per board implements
//! it; `main.rs` picks one (the only one today: [`mps2`]). A port to an STM32F7/H7 is such a file, a
//! `memory.x` and a feature (docs/src/pil.md, "Porting").

pub mod mps2;

/// A board the firmware runs on.
pub trait Board {
    /// Names the board, its clock and its counter in the boot announcement.
    fn describe(&self, out: &mut dyn core::fmt::Write) -> core::fmt::Result;
    /// The next byte from the master, if one has arrived (never blocks).
    fn read_byte(&mut self) -> Option<u8>;
    /// Sleeps until a byte may have arrived (an interrupt), or returns at once if one is waiting.
    /// Polling the port without a pause would also work, but under QEMU every poll of a device
    /// register takes the emulator's global lock, which starves the thread that delivers the bytes.
    fn wait_for_byte(&mut self);
    /// Sends one byte to the master (blocks while the transmitter is busy).
    fn write_byte(&mut self, byte: u8);
    /// The free-running counter, in [`Board::TICK_BITS`] bits; differences modulo 2^bits time code.
    fn ticks() -> u32;
    /// Width of the counter: 24 for SysTick, 32 for the DWT cycle counter.
    const TICK_BITS: u32;
    /// A line for the developer (QEMU: semihosting to its stderr); a board without a debug channel
    /// drops it.
    fn report(line: &str);
    /// Stops after a panic: on QEMU with exit code 1.
    fn fail() -> !;
}

/// `later − earlier` of a counter that wraps at 2^bits.
pub fn elapsed(earlier: u32, later: u32, bits: u32) -> u32 {
    let mask = if bits >= 32 {
        u32::MAX
    } else {
        (1 << bits) - 1
    };
    later.wrapping_sub(earlier) & mask
}
