/* Minimal Cortex-M4F startup: vector table, FPU enable, .data copy, .bss clear, main(). No C++
 * runtime and no static constructors (the linker script refuses them). Faults end the run with
 * a failure through semihosting so that a test never hangs. */
#include <stdint.h>

#include "semihost.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

void Reset_Handler(void) __attribute__((noreturn));
void Default_Handler(void) __attribute__((noreturn));

void Reset_Handler(void) {
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  const uint32_t* src = &_sidata;
  uint32_t* dst;
  *cpacr |= 0xFu << 20; /* CP10, CP11 full access: the FPU, before any floating-point instruction */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  for (dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  rkse_semihost_exit(main());
}

void Default_Handler(void) {
  rkse_semihost_puts("rkse target: fault or unexpected interrupt\n");
  rkse_semihost_exit(3);
}

typedef void (*rkse_vector)(void);
/* Initial SP, reset, NMI, HardFault, MemManage, BusFault, UsageFault, 4 reserved, SVC, DebugMon,
 * reserved, PendSV, SysTick. External interrupts are not used by the examples. */
__attribute__((section(".isr_vector"), used)) const rkse_vector rkse_vector_table[16] = {
    (rkse_vector)(uintptr_t)&_estack, Reset_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, 0, 0, 0, 0, Default_Handler,
    Default_Handler, 0, Default_Handler, Default_Handler};
