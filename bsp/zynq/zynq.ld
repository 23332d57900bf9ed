/* Zynq-7000 bare-metal image, loaded into DDR at 0x00100000 (below it sits the OCM
 * mapping the boot ROM uses). The whole image, stacks included, must also fit the 256 KiB
 * OCM, checked at the end. */
ENTRY(_reset)

MEMORY
{
  DDR (rwx) : ORIGIN = 0x00100000, LENGTH = 255M
}

IRQ_STACK_SIZE = 4K;
SYS_STACK_SIZE = 64K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > DDR
  .text : {
    *(.text.boot)
    *(.text .text.*)
  } > DDR
  .rodata : ALIGN(8) { *(.rodata .rodata.*) } > DDR
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > DDR
  .init_array : ALIGN(4) {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > DDR
  .data : ALIGN(8) { *(.data .data.*) } > DDR
  .bss (NOLOAD) : ALIGN(8) {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > DDR
  .stack (NOLOAD) : ALIGN(16) {
    . += IRQ_STACK_SIZE;
    __irq_stack_top = .;
    . += SYS_STACK_SIZE;
    __sys_stack_top = .;
  } > DDR
  __image_end = .;

  /* No heap: nothing may need one. */
  /DISCARD/ : { *(.heap) }
}

ASSERT(__image_end - ORIGIN(DDR) <= 256K, "image (with stacks) no longer fits the 256 KiB OCM")
