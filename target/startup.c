/* Reset and fault handling shared by every board: vector table, FPU enable,
   .data copy, .bss zeroing, stack painting, main, and a fault handler that
   reports the fault status registers and exits nonzero. */
#include "counter.h"
#include "semihost.h"

extern unsigned long __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];
extern unsigned long __stack_top[], __stack_limit[];

int main(void);
void irkgen_reset_handler(void);
void irkgen_fault_handler(void);
void irkgen_systick_handler(void);

#define STACK_PAINT 0xA5A5A5A5UL
#define REG(addr) (*(volatile unsigned long*)(addr))

/* Bytes of stack ever used since reset (painted words overwritten). */
unsigned long irkgen_stack_high_water(void)
{
    const unsigned long* p = __stack_limit;
    while (p < __stack_top && *p == STACK_PAINT) ++p;
    return (unsigned long)((const char*)__stack_top - (const char*)p);
}

void irkgen_reset_handler(void)
{
    unsigned long* dst;
    const unsigned long* src;
#if defined(__ARM_FP)
    /* CPACR: full access to CP10 and CP11 before any FP instruction. */
    REG(0xE000ED88UL) |= 0xFUL << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
    for (dst = __data_start, src = __data_load; dst < __data_end;) *dst++ = *src++;
    for (dst = __bss_start; dst < __bss_end;) *dst++ = 0;
    /* Paint the stack below the current frame for the high-water mark. */
    {
        unsigned long* sp;
        __asm__ volatile("mov %0, sp" : "=r"(sp));
        for (dst = __stack_limit; dst < sp - 16;) *dst++ = STACK_PAINT;
    }
    semihost_exit(main());
}

void irkgen_fault_handler(void)
{
    unsigned long status[4];
    status[0] = REG(0xE000ED28UL); /* CFSR */
    status[1] = REG(0xE000ED2CUL); /* HFSR */
    status[2] = REG(0xE000ED34UL); /* MMFAR */
    status[3] = REG(0xE000ED38UL); /* BFAR */
    semihost_write_hex32("fault CFSR HFSR MMFAR BFAR", status, 4);
    semihost_exit(3);
}

typedef void (*handler)(void);

struct vector_table {
    unsigned long* initial_stack;
    handler exceptions[15]; /* reset, NMI, HardFault, ... SysTick */
};

/* No peripheral interrupt is used; unused system exceptions fault. */
__attribute__((section(".vectors"), used)) const struct vector_table irkgen_vectors = {
    __stack_top,
    {irkgen_reset_handler, irkgen_fault_handler, irkgen_fault_handler, irkgen_fault_handler, irkgen_fault_handler,
     irkgen_fault_handler, 0, 0, 0, 0, irkgen_fault_handler, irkgen_fault_handler, 0, irkgen_fault_handler,
     irkgen_systick_handler}};
