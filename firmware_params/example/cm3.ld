/* Linker script for the Cortex-M3 test image (foldhand firmware_params/example).
 * Runs on qemu-system-arm's lm3s6965evb (flash at 0x00000000, SRAM at 0x20000000). The lengths
 * are those of the STM32F103C8T6 (64 KB flash, 20 KB SRAM), so an image that links here also fits
 * the hand's controller; on the STM32 the flash is aliased at 0 when booting from flash. */
ENTRY(hand_reset_handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 64K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 20K
}

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : {
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : {
    _sdata = .;
    *(.data*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : {
    _sbss = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
}
