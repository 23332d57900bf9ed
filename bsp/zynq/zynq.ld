/* Zynq-7000 bare-metal image, loaded into DDR at 0x00100000 (below it sits the OCM
 * mapping the boot ROM uses). The whole image, stacks and translation table included, must
 * also fit the 256 KiB OCM, checked at the end. Stack sizes are checked against the
 * worst case -fstack-usage computes (tools/image_budget.py). */
ENTRY(_reset)

MEMORY
{
  DDR (rwx) : ORIGIN = 0x00100000, LENGTH = 255M
}

SYS_STACK_SIZE = 36K;   /* boot (the LQR design: ~32 KiB), main loop and slow step */
IRQ_STACK_SIZE = 2K;    /* the tick and the UARTs: 584 B worst case (image_budget.py), 3.5x */
ABT_STACK_SIZE = 1K;    /* abort, undefined, supervisor call: report and stop; 216 B worst */
FIQ_STACK_SIZE = 256;   /* no FIQ is enabled: only the report of an unexpected one */

SECTIONS
{
  /* First-level translation table: 4096 section entries, 16 KiB aligned. First, at the
   * image's origin (16 KiB aligned itself), so that its alignment costs no padding: placed
   * after .bss it made the image grow in 16 KiB steps whenever .bss crossed a boundary. */
  .mmu_table (NOLOAD) : ALIGN(16384) { *(.mmu_table) } > DDR
  .vectors : ALIGN(32) { KEEP(*(.vectors)) } > DDR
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
  .data : ALIGN(8) {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > DDR
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : ALIGN(8) {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > DDR
  .stack (NOLOAD) : ALIGN(16) {
    __stack_start = .;
    . += FIQ_STACK_SIZE;
    __fiq_stack_top = .;
    . += ABT_STACK_SIZE;
    __abt_stack_top = .;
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
