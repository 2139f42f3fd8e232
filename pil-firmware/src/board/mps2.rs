//! ARM's MPS2 FPGA board with the AN500 image (Cortex-M7), as QEMU's `-M mps2-an500` models it:
//! UART0 (CMSDK APB UART at 0x4000_4000) to the master, SysTick as the counter, semihosting for
//! reports and the exit code.
//!
//! SysTick counts the core clock (CLKSOURCE = 1), 25 MHz on this board. QEMU does not model the
//! DWT cycle counter (its DWT registers read as zero), and without `-icount` its clock is the host's.
//! With `-icount shift=0` every instruction takes 1 ns of virtual time, so a SysTick tick is 40
//! instructions: the boot announcement measures that against a loop of known length.

use core::ptr::{read_volatile, write_volatile};

use cortex_m::interrupt::InterruptNumber;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::{NVIC, SYST};
use cortex_m_rt::exception;

use super::Board;

/// CMSDK APB UART0 of the MPS2 (Application Note AN500 memory map).
const UART0: usize = 0x4000_4000;
const DATA: usize = 0x00;
const STATE: usize = 0x04;
const CTRL: usize = 0x08;
const BAUDDIV: usize = 0x10;
const STATE_TX_FULL: u32 = 1 << 0;
const STATE_RX_FULL: u32 = 1 << 1;
const CTRL_TX_ENABLE: u32 = 1 << 0;
const CTRL_RX_ENABLE: u32 = 1 << 1;
const CTRL_RX_INTERRUPT: u32 = 1 << 3;
/// INTSTATUS / INTCLEAR (write 1 to clear).
const INTCLEAR: usize = 0x0C;
const INT_RX: u32 = 1 << 1;
/// The board's peripheral clock.
const CLOCK_HZ: u32 = 25_000_000;
/// 115 200 Bd (QEMU carries the bytes at the speed of its character device, whatever the divisor,
/// but refuses to send with a divisor below 16).
const BAUD: u32 = 115_200;

/// The board, owning SysTick (configured once, then only read).
/// UART0's receive interrupt: IRQ 0 of the MPS2's NVIC.
#[derive(Clone, Copy)]
struct Uart0Rx;

// SAFETY: 0 is the number of UART0's RX interrupt on this board, a valid external interrupt.
unsafe impl InterruptNumber for Uart0Rx {
    fn number(self) -> u16 {
        0
    }
}

pub struct Mps2An500 {
    _syst: SYST,
}

impl Mps2An500 {
    /// Enables UART0 and starts SysTick free-running on the core clock.
    pub fn new(mut syst: SYST) -> Mps2An500 {
        // SAFETY: UART0's registers exist at these addresses on this board; nothing else drives them.
        unsafe {
            write_volatile((UART0 + BAUDDIV) as *mut u32, CLOCK_HZ / BAUD);
            write_volatile(
                (UART0 + CTRL) as *mut u32,
                CTRL_TX_ENABLE | CTRL_RX_ENABLE | CTRL_RX_INTERRUPT,
            );
        }
        // SAFETY: the handler of this interrupt (`DefaultHandler` below) only acknowledges it, so
        // unmasking it breaks no critical section.
        unsafe { NVIC::unmask(Uart0Rx) };
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(0x00FF_FFFF);
        syst.clear_current();
        syst.enable_counter();
        Mps2An500 { _syst: syst }
    }

    fn state(&self) -> u32 {
        // SAFETY: a read of UART0's STATE register, which has no side effect.
        unsafe { read_volatile((UART0 + STATE) as *const u32) }
    }
}

impl Board for Mps2An500 {
    const TICK_BITS: u32 = 24;

    fn describe(&self, out: &mut dyn core::fmt::Write) -> core::fmt::Result {
        write!(
            out,
            "board mps2-an500 (Cortex-M7); link UART0 {BAUD} Bd; counter SysTick (24 bit, core clock {CLOCK_HZ} Hz)"
        )
    }

    fn read_byte(&mut self) -> Option<u8> {
        if self.state() & STATE_RX_FULL == 0 {
            return None;
        }
        // SAFETY: reading DATA takes the received byte and clears RX_FULL; UART0 exists on this board.
        Some(unsafe { read_volatile((UART0 + DATA) as *const u32) } as u8)
    }

    fn wait_for_byte(&mut self) {
        // With interrupts masked, a byte that arrives between the check and WFI still ends WFI
        // (a pending interrupt wakes the core even when masked); unmasking then runs the handler.
        cortex_m::interrupt::disable();
        if self.state() & STATE_RX_FULL == 0 {
            cortex_m::asm::wfi();
        }
        // SAFETY: re-enables what was disabled above; no critical section is open here.
        unsafe { cortex_m::interrupt::enable() };
    }

    fn write_byte(&mut self, byte: u8) {
        while self.state() & STATE_TX_FULL != 0 {}
        // SAFETY: writing DATA sends the byte; the transmitter is not full (checked above).
        unsafe { write_volatile((UART0 + DATA) as *mut u32, byte as u32) }
    }

    fn ticks() -> u32 {
        // SysTick counts down: report an up-counter.
        0x00FF_FFFF - SYST::get_current()
    }

    fn report(line: &str) {
        cortex_m_semihosting::heprintln!("{}", line);
    }

    fn fail() -> ! {
        cortex_m_semihosting::debug::exit(cortex_m_semihosting::debug::EXIT_FAILURE);
        #[allow(clippy::empty_loop)]
        loop {}
    }
}

/// Every interrupt of the board: UART0's RX interrupt only wakes the core from WFI, so it is
/// acknowledged; the byte is read by the main loop.
#[exception]
unsafe fn DefaultHandler(irqn: i16) {
    if irqn == 0 {
        // SAFETY: INTCLEAR of UART0 exists on this board; writing RX clears that interrupt only.
        unsafe { write_volatile((UART0 + INTCLEAR) as *mut u32, INT_RX) };
    }
}
