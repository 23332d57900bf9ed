/* Zynq-7000 bare-metal entry: vector table, CPU0-only boot, one stack per processor mode,
 * VFP/NEON on, a loader's MMU and caches off, .data copied and .bss cleared, the tick's path
 * copied into the OCM and the vectors set there, then zynq_boot() (C++: MMU and caches,
 * static constructors, main). CPU1 parks in WFE.
 *
 * IRQ: the handler saves what AAPCS lets a C++ function clobber, VFP included (the tick
 * converts leg positions to float), calls zynq_irq() on the IRQ stack, and returns.
 * Every other exception saves the registers of the interrupted code into the fault record
 * and calls zynq_exception(kind, record) on the abort stack, which never returns. A data
 * abort taken while zynq_probe_active is set (bsp/zynq/probe.hpp) is a probe of an absent
 * device instead: the faulting load is skipped and zynq_probe_faulted set. */
    .syntax unified
    .arm

    .equ MODE_FIQ, 0x11
    .equ MODE_IRQ, 0x12
    .equ MODE_SVC, 0x13
    .equ MODE_ABT, 0x17
    .equ MODE_UND, 0x1B
    .equ MODE_SYS, 0x1F
    .equ NO_INT, 0xC0              /* I and F masked */

    /* Exception kinds, as bsp/zynq/exceptions.hpp numbers them. */
    .equ EXC_UNDEF, 1
    .equ EXC_SVC, 2
    .equ EXC_PREFETCH, 3
    .equ EXC_DATA, 4
    .equ EXC_FIQ, 5

    /* [start, end) from its load address, a word at a time (nothing when they are the
     * same: loaded where it runs), and [start, end) cleared. r0-r3. */
    .macro copy_words start, end, load
    ldr     r0, =\start
    ldr     r1, =\end
    ldr     r2, =\load
    cmp     r0, r2
    beq     9f
8:  cmp     r0, r1
    ldrlo   r3, [r2], #4
    strlo   r3, [r0], #4
    blo     8b
9:
    .endm
    .macro zero_words start, end
    ldr     r0, =\start
    ldr     r1, =\end
    mov     r2, #0
8:  cmp     r0, r1
    strlo   r2, [r0], #4
    blo     8b
    .endm

    .section .vectors, "ax"
    .align 5                        /* VBAR needs 32-byte alignment */
    .global _vectors
_vectors:
    b   _reset
    b   _undef
    b   _svc
    b   _prefetch
    b   _data_abort
    b   _reset                      /* reserved: never taken */
    b   _irq
    b   _fiq

    .section .text.boot, "ax"
    .global _reset
_reset:
    cpsid   aif

    mrc     p15, 0, r0, c0, c0, 5   /* MPIDR: only CPU0 runs the firmware */
    ands    r0, r0, #3
    bne     _park

    msr     cpsr_c, #(MODE_IRQ | NO_INT)
    ldr     sp, =__irq_stack_top
    msr     cpsr_c, #(MODE_FIQ | NO_INT)
    ldr     sp, =__fiq_stack_top
    msr     cpsr_c, #(MODE_ABT | NO_INT)
    ldr     sp, =__abt_stack_top
    msr     cpsr_c, #(MODE_UND | NO_INT)
    ldr     sp, =__abt_stack_top    /* undefined instructions share the abort stack */
    msr     cpsr_c, #(MODE_SVC | NO_INT)
    ldr     sp, =__abt_stack_top    /* so do supervisor calls (none are made) */
    msr     cpsr_c, #(MODE_SYS | NO_INT)
    ldr     sp, =__sys_stack_top    /* System mode: the firmware's own stack */

    /* Full access to cp10/cp11 (VFP, NEON), then FPEXC.EN. */
    mrc     p15, 0, r0, c1, c0, 2
    orr     r0, r0, #(0xF << 20)
    mcr     p15, 0, r0, c1, c0, 2
    isb
    mov     r0, #0x40000000
    vmsr    fpexc, r0

    bl      zynq_mmu_and_caches_off /* whatever a loader left on (bsp/zynq/mmu.hpp) */

    /* .data from its load address (the same as its run address when loaded by JTAG or
     * QEMU; different when an image in flash or OCM is copied to DDR). */
    copy_words __data_start, __data_end, __data_load
    zero_words __bss_start, __bss_end

    /* The tick's path into the OCM (zynq.ld): loaded in DDR with the rest, run from the
     * OCM. The vectors are part of it, so VBAR points at them only once they are there. */
    copy_words __tick_text_start, __tick_text_end, __tick_text_load
    zero_words __tick_bss_start, __tick_bss_end
    ldr     r0, =_vectors
    mcr     p15, 0, r0, c12, c0, 0  /* VBAR */
    isb

    bl      zynq_boot               /* never returns */
_park:
    wfe
    b       _park

/* ---- IRQ ------------------------------------------------------------------------- */
    .section .text.tick.entry, "ax"  /* with the vectors, in the OCM (zynq.ld) */
_irq:
    sub     lr, lr, #4              /* return address */
    push    {r0-r3, r12, lr}
    vmrs    r0, fpscr
    push    {r0}
    vpush   {d0-d7}
    vpush   {d16-d31}
    mov     r1, sp                  /* keep the stack 8-byte aligned for the call */
    and     r1, r1, #4
    sub     sp, sp, r1
    push    {r1, r2}
    bl      zynq_irq
    pop     {r1, r2}
    add     sp, sp, r1
    vpop    {d16-d31}
    vpop    {d0-d7}
    pop     {r0}
    vmsr    fpscr, r0
    ldm     sp!, {r0-r3, r12, pc}^  /* restores CPSR from SPSR */

/* ---- the other exceptions ---------------------------------------------------------- */
_data_abort:
    /* A probe: skip the faulting load (lr = it + 8), flag it, carry on. */
    push    {r0, r1}
    ldr     r0, =zynq_probe_active
    ldr     r1, [r0]
    cmp     r1, #0
    beq     1f
    ldr     r0, =zynq_probe_faulted
    mov     r1, #1
    str     r1, [r0]
    pop     {r0, r1}
    subs    pc, lr, #4
1:  pop     {r0, r1}
    sub     lr, lr, #8              /* the faulting instruction */
    mov     r12, #EXC_DATA
    b       _fatal
_undef:
    sub     lr, lr, #4              /* ARM state: the undefined instruction */
    mov     r12, #EXC_UNDEF
    b       _fatal
_svc:
    sub     lr, lr, #4
    mov     r12, #EXC_SVC
    b       _fatal
_prefetch:
    sub     lr, lr, #4              /* the instruction that could not be fetched */
    mov     r12, #EXC_PREFETCH
    b       _fatal
_fiq:
    sub     lr, lr, #4
    mov     r12, #EXC_FIQ
    b       _fatal

/* r12 = kind, lr = where. Saves r0-r11 and the interrupted mode's sp and lr into
 * zynq_fault_record (r0-r11, sp, lr, pc, cpsr), then calls zynq_exception. */
_fatal:
    push    {r0}
    ldr     r0, =zynq_fault_record
    add     r0, r0, #4
    stmia   r0, {r1-r11}            /* r1..r11 at words 1..11 */
    sub     r0, r0, #4
    pop     {r1}
    str     r1, [r0]                /* r0 at word 0 */
    str     lr, [r0, #56]           /* pc: word 14 */
    mrs     r1, spsr
    str     r1, [r0, #60]           /* cpsr of the interrupted code: word 15 */
    /* Its sp and lr: from System mode (the firmware's), with interrupts still masked. */
    mrs     r2, cpsr
    msr     cpsr_c, #(MODE_SYS | NO_INT)
    str     sp, [r0, #48]
    str     lr, [r0, #52]
    msr     cpsr_c, r2
    mov     r1, r0
    mov     r0, r12
    ldr     sp, =__abt_stack_top    /* a fresh stack: the old one may be what failed */
    bl      zynq_exception
4:  b       4b
