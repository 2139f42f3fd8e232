/* The board's memory for cortex-m-rt's link.x. QEMU's mps2-an500 has 4 MB of code SRAM at 0 and
   4 MB of data SRAM at 0x20000000; the firmware is held to 1 MB / 256 KB, what the smallest board it
   is meant for has (STM32F746: 1 MB flash, 320 KB SRAM), so that `size` tells whether it fits. A port
   replaces this file with its chip's map (docs/src/pil.md, "Porting"). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1M
  RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}
