/* Instruction/cycle counter for the firmware. Under QEMU with -icount the
   SysTick timer advances with executed instructions (deterministically); on
   silicon the DWT cycle counter gives cycles. Exact per-region instruction
   counts come from the QEMU plugin (qemu/plugin) through the markers. */
#ifndef IRKGEN_COUNTER_H
#define IRKGEN_COUNTER_H

/* Starts the counter from zero. */
void counter_start(void);
/* Ticks since counter_start: SysTick ticks (QEMU) or cycles (DWT). */
unsigned long counter_read(void);
/* 1 if the DWT cycle counter is present and counting (real silicon). */
int counter_is_cycles(void);

/* Region markers: the plugin counts the instructions executed between a call
   of irkgen_marker_begin and the next call of irkgen_marker_end. */
void irkgen_marker_begin(void);
void irkgen_marker_end(void);

#endif
