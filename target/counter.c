#include "counter.h"

#ifndef IRKGEN_HOSTED /* natively (semihost.h) only the markers exist */
#define REG(addr) (*(volatile unsigned long*)(addr))
#define SYST_CSR REG(0xE000E010UL)
#define SYST_RVR REG(0xE000E014UL)
#define SYST_CVR REG(0xE000E018UL)
#define DEMCR REG(0xE000EDFCUL)
#define DWT_CTRL REG(0xE0001000UL)
#define DWT_CYCCNT REG(0xE0001004UL)

static volatile unsigned long systick_wraps;
static int use_dwt;

void irkgen_systick_handler(void)
{
    ++systick_wraps;
}

void counter_start(void)
{
    /* DWT: enable trace, reset and start the cycle counter; QEMU does not
       emulate it (it reads 0), so fall back to SysTick there. */
    DEMCR |= 1UL << 24;
    DWT_CYCCNT = 0;
    DWT_CTRL |= 1UL;
    use_dwt = DWT_CYCCNT != 0 || DWT_CYCCNT != 0;
    systick_wraps = 0;
    SYST_CSR = 0;
    SYST_RVR = 0x00FFFFFFUL;
    SYST_CVR = 0;
    SYST_CSR = 7UL; /* processor clock, interrupt on wrap, enable */
}

unsigned long counter_read(void)
{
    unsigned long wraps, value;
    if (use_dwt) return DWT_CYCCNT;
    do {
        wraps = systick_wraps;
        value = SYST_CVR;
    } while (wraps != systick_wraps);
    return wraps * 0x01000000UL + (0x00FFFFFFUL - value);
}

int counter_is_cycles(void)
{
    return use_dwt;
}

#endif

/* Kept out of line and distinct so the plugin can watch their addresses. */
__attribute__((noinline)) void irkgen_marker_begin(void)
{
    __asm__ volatile("" ::: "memory");
}

__attribute__((noinline)) void irkgen_marker_end(void)
{
    __asm__ volatile("nop" ::: "memory");
}
