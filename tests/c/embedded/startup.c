/* Minimal Cortex-M4F start-up for the hialpha C firmware on QEMU mps2-an386: vector table,
 * .data copy and .bss clear, FPU enable, newlib semihosting handles, then main() and exit(). A
 * fault prints its name over semihosting and exits with status 3, so a crash fails the test
 * instead of hanging QEMU. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t __data_start__, __data_end__, __data_load__, __bss_start__, __bss_end__;
extern uint32_t __stack_top__;
extern void initialise_monitor_handles(void);
int main(void);

void Reset_Handler(void);
void Fault_Handler(void);

/* Coprocessor access control register: CP10 and CP11 (the FPU) full access = bits 20..23. */
#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

void Reset_Handler(void) {
    uint32_t *src = &__data_load__, *dst = &__data_start__;
    while (dst < &__data_end__) *dst++ = *src++;
    for (dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0;
    SCB_CPACR |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
    initialise_monitor_handles();
    exit(main());
}

void Fault_Handler(void) {
    uint32_t ipsr;
    __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
    printf("FAULT: exception %lu\n", (unsigned long)(ipsr & 0x1FFu));
    exit(3);
}

/* Initial stack pointer, reset, NMI, HardFault, MemManage, BusFault, UsageFault. */
__attribute__((section(".vectors"), used)) static void (*const vectors[])(void) = {
    (void (*)(void))(&__stack_top__),
    Reset_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
};
