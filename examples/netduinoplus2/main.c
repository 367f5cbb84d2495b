/* Crane integrator on the STM32F405: ten shooting intervals of an NMPC
   simulation with constant controls, each one call of the generated
   integrator with its sensitivities. Output goes through semihosting (a
   debugger, or QEMU); the exit status is 0 when every call succeeded. */
#include "counter.h"
#include "crane_integrator.h"
#include "semihost.h"

static crane_memory memory;

int main(void)
{
    crane_real x[CRANE_NX] = {0.5f, 0.1f, 0.7f, -0.1f, 0.5f, -0.07f, 0.2f, -0.3f};
    static const crane_real u[CRANE_NU] = {0.1f, -0.2f};
    crane_real dx[CRANE_NX * CRANE_NW];
    int interval;
    crane_init(&memory);
    counter_start();
    for (interval = 0; interval < 10; ++interval) {
        const int status = crane_integrate(&memory, (crane_real)interval * CRANE_HORIZON, x, u, 0, x, dx);
        if (status != CRANE_STATUS_OK) {
            semihost_write_count("failed with status", (unsigned long)status);
            return 1;
        }
    }
    semihost_write_count(counter_is_cycles() ? "cycles for 10 calls" : "systick ticks for 10 calls", counter_read());
    semihost_write("ok\n");
    return 0;
}
