/* Zynq-7000 bare-metal entry: vector table, CPU0-only boot, per-mode stacks, VFP/NEON
 * enable, .bss zeroing and static constructors, then main(). CPU1 parks in WFE.
 * The MMU and caches stay off for now (so code is built with -mno-unaligned-access). */
    .syntax unified
    .arm

    .section .vectors, "ax"
    .align 5                        /* VBAR needs 32-byte alignment */
    .global _vectors
_vectors:
    b   _reset                      /* reset */
    b   _unexpected                 /* undefined instruction */
    b   _unexpected                 /* supervisor call */
    b   _unexpected                 /* prefetch abort */
    b   _unexpected                 /* data abort */
    b   _unexpected                 /* reserved */
    b   _unexpected                 /* IRQ: no interrupt is enabled yet */
    b   _unexpected                 /* FIQ */

    .section .text.boot, "ax"
    .global _reset
_reset:
    cpsid   aif
    ldr     r0, =_vectors
    mcr     p15, 0, r0, c12, c0, 0  /* VBAR */

    mrc     p15, 0, r0, c0, c0, 5   /* MPIDR: only CPU0 runs the firmware */
    ands    r0, r0, #3
    bne     _park

    cps     #0x12                   /* IRQ mode stack */
    ldr     sp, =__irq_stack_top
    cps     #0x1F                   /* System mode: the firmware's own stack */
    ldr     sp, =__sys_stack_top

    /* Full access to cp10/cp11 (VFP, NEON), then FPEXC.EN. */
    mrc     p15, 0, r0, c1, c0, 2
    orr     r0, r0, #(0xF << 20)
    mcr     p15, 0, r0, c1, c0, 2
    isb
    mov     r0, #0x40000000
    vmsr    fpexc, r0

    ldr     r0, =__bss_start
    ldr     r1, =__bss_end
    mov     r2, #0
1:  cmp     r0, r1
    strlo   r2, [r0], #4
    blo     1b

    ldr     r4, =__init_array_start
    ldr     r5, =__init_array_end
2:  cmp     r4, r5
    ldrlo   r3, [r4], #4
    blxlo   r3
    blo     2b

    bl      main
_park:
    wfe
    b       _park

_unexpected:
    /* An exception nothing handles yet: stop here so a debugger shows where. */
    b       _unexpected
