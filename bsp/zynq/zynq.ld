/* Zynq-7000 bare-metal image, loaded into DDR at 0x00100000 (below it sits the OCM
 * mapping the boot ROM uses) and run from there, except for the 1 kHz tick's path: its code
 * (the exception vectors and entries, the interrupt handler, the tick, the fast loop, the
 * UART interrupts), its data (the Firmware object, the UART rings) and the IRQ, FIQ and
 * abort stacks run from the on-chip memory, which answers in a fixed few cycles whatever
 * the DDR controller is doing. Those sections are loaded in DDR too (every loader - the FSBL,
 * OpenOCD, QEMU - then writes DDR only) and startup.S copies them up before anything runs
 * there. tools/image_budget.py checks that every function the interrupt can reach is in the
 * OCM, and bounds the stacks by the worst case -fstack-usage computes. */
ENTRY(_reset)

MEMORY
{
  DDR (rwx) : ORIGIN = 0x00100000, LENGTH = 255M
  /* The high 64 KiB of OCM, mapped there by the boot ROM and left there by the FSBL, less
   * its last 512 B, where the boot ROM keeps the other CPU waiting (UG585 6.1.10). QEMU's
   * OCM spans 0xFFFC0000-0xFFFFFFFF. */
  OCM (rwx) : ORIGIN = 0xFFFF0000, LENGTH = 0xFE00
}

SYS_STACK_SIZE = 36K;   /* boot (the LQR design: ~32 KiB), main loop and slow step */
IRQ_STACK_SIZE = 2K;    /* the tick and the UARTs: 584 B worst case (image_budget.py), 3.5x */
ABT_STACK_SIZE = 1K;    /* abort, undefined, supervisor call: report and stop; 216 B worst */
FIQ_STACK_SIZE = 256;   /* no FIQ is enabled: only the report of an unexpected one */

SECTIONS
{
  /* First-level translation table: 4096 section entries, 16 KiB aligned. First, at the
   * image's origin (16 KiB aligned itself), so that its alignment costs no padding. */
  .mmu_table (NOLOAD) : ALIGN(16384) { *(.mmu_table) } > DDR

  /* ---- the tick's path, in the OCM ---- */
  .tick_text : ALIGN(32) {
    __tick_text_start = .;
    KEEP(*(.vectors))
    *(.text.tick .text.tick.*)
    *(.text._ZN7stewart3bsp4zynq7IrqUart*)   /* the UARTs' interrupt and their rings (inline: by name) */
    *libc_nano.a:lib_a-memcpy.o(.text .text.*)   /* the tick copies its setpoint */
    *fast_loop.cpp.obj(.text .text.* .rodata .rodata.*)
    *fast_loop_built_in.cpp.obj(.text .text.* .rodata .rodata.*)
    . = ALIGN(8);
    __tick_text_end = .;
  } > OCM AT > DDR
  __tick_text_load = LOADADDR(.tick_text);
  .tick_bss (NOLOAD) : ALIGN(8) {
    __tick_bss_start = .;
    *(.bss.tick .bss.tick.*)
    . = ALIGN(4);
    __tick_bss_end = .;
  } > OCM
  .tick_stack (NOLOAD) : ALIGN(16) {
    __stack_start = .;
    . += FIQ_STACK_SIZE;
    __fiq_stack_top = .;
    . += ABT_STACK_SIZE;
    __abt_stack_top = .;
    . += IRQ_STACK_SIZE;
    __irq_stack_top = .;
  } > OCM
  __ocm_end = .;

  /* ---- everything else, in DDR ---- */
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
  .sys_stack (NOLOAD) : ALIGN(16) {
    __sys_stack_bottom = .;
    . += SYS_STACK_SIZE;
    __sys_stack_top = .;
  } > DDR
  __image_end = .;

  /* No heap: nothing may need one. */
  /DISCARD/ : { *(.heap) }
}
