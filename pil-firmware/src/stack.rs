//! The stack's high-water mark by painting: at boot every word between the end of the static data
//! and the stack pointer gets a pattern; the deepest word that lost it is the deepest the stack went.

use core::ptr::{addr_of, read_volatile, write_volatile};

const PAINT: u32 = 0xA5A5_A5A5;
/// Words left alone below the stack pointer while painting (the painting code's own frame).
const MARGIN_WORDS: usize = 64;
/// Painted words in a row below the mark that end the search for a deeper one (256 bytes).
const INTACT_RUN: usize = 64;

extern "C" {
    /// cortex-m-rt: the first address after the static data (.data, .bss, .uninit).
    static __sheap: u32;
    /// cortex-m-rt: the initial stack pointer, the top of RAM.
    static _stack_start: u32;
}

/// The painted region and the deepest stack word seen in use so far.
pub struct StackGauge {
    bottom: usize,
    top: usize,
    /// The lowest address found unpainted.
    deepest: usize,
}

impl StackGauge {
    /// Paints the free stack. Call once, early in `main`.
    pub fn paint() -> StackGauge {
        // Only the symbols' addresses are taken (the linker defines them; nothing is read).
        let (bottom, top) = (addr_of!(__sheap) as usize, addr_of!(_stack_start) as usize);
        let sp = cortex_m::register::msp::read() as usize;
        let end = sp - 4 * MARGIN_WORDS;
        let mut at = bottom;
        while at < end {
            // SAFETY: [bottom, end) is RAM between the statics and the live stack, used by nothing.
            unsafe { write_volatile(at as *mut u32, PAINT) };
            at += 4;
        }
        StackGauge {
            bottom,
            top,
            deepest: end,
        }
    }

    /// Bytes of stack used at the deepest since boot. Looks below the last mark only, until
    /// [`INTACT_RUN`] painted words in a row (a frame may leave a slot unwritten), so it is cheap
    /// when the stack did not grow.
    pub fn high_water(&mut self) -> u32 {
        let mut at = self.deepest;
        let mut intact = 0;
        while at > self.bottom && intact < INTACT_RUN {
            at -= 4;
            // SAFETY: `at` is in the painted region [bottom, top).
            if unsafe { read_volatile(at as *const u32) } == PAINT {
                intact += 1;
            } else {
                intact = 0;
                self.deepest = at;
            }
        }
        (self.top - self.deepest) as u32
    }

    /// Bytes painted (the stack can grow this far before it meets the statics).
    pub fn free(&self) -> u32 {
        (self.top - self.bottom) as u32
    }
}
