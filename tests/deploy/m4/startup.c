/* Reset and vector table for QEMU's mps2-an386 (Cortex-M4F): copy .data, zero .bss,
   enable the FPU, run main() and leave through semihosting with its status. */
#include <stdint.h>

#include "semihost.h"

extern uint32_t _data_start, _data_end, _data_load, _bss_start, _bss_end, _stack_top;
int main(void);
void reset_handler(void);

static void fault_handler(void)
{
    semihost_write("fault\n");
    semihost_exit(3);
}

/* The table the core reads at reset: the initial stack pointer, then reset, NMI,
   HardFault, MemManage, BusFault and UsageFault. */
struct vector_table {
    const uint32_t *stack_top;
    void (*handlers[6])(void);
};

__attribute__((section(".vectors"), used)) static const struct vector_table vectors = {
    &_stack_top,
    {reset_handler, fault_handler, fault_handler, fault_handler, fault_handler, fault_handler},
};

/* Kept out of line and before any float: with -mfloat-abi=hard the compiler may use FPU
   registers in any function, and they fault until CPACR grants access to CP10/CP11. */
__attribute__((noinline)) static void enable_fpu(void)
{
    volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= (0xFu << 20); /* CP10 and CP11: full access */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
}

void reset_handler(void)
{
    enable_fpu();
    const uint32_t *src = &_data_load;
    for (uint32_t *dst = &_data_start; dst < &_data_end;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &_bss_start; dst < &_bss_end;) {
        *dst++ = 0;
    }
    semihost_exit(main());
}
