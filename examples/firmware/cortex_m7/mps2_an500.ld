/* Memory map of the Arm MPS2 FPGA image AN500 (Cortex-M7), as QEMU's mps2-an500 models it:
 * 4 MB of ZBT SSRAM1 at 0x00000000 holds the code and the vector table (the image's "flash"),
 * 4 MB of ZBT SSRAM2/3 at 0x20000000 the data, the zero-initialised data and the stack.
 * QEMU's -kernel loads each section at its load address; the start-up code copies .data from
 * flash to RAM and zeroes .bss, as on a real MCU. There is no heap: no region, no _end/end
 * symbol for _sbrk, so an image that tried to allocate would not link. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)
STACK_SIZE = 16K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start__ = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_bottom__ = .;
    . = . + STACK_SIZE;
    . = ALIGN(8);
    __stack_top__ = .;
  } > RAM

}
