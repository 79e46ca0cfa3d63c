/* Bare-metal Cortex-M3 start-up and ARM semihosting (qemu-system-arm -semihosting-config
 * enable=on,target=native). Vector table, reset handler (copy .data, zero .bss), fault handlers
 * that exit with a failure code, and output through SYS_WRITE0. No C library is linked. */
#include <stddef.h>
#include <stdint.h>

#include "platform.h"

#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026

static int semihost_call(int op, const void* arg) {
  register int r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void platform_write(const char* text) {
  semihost_call(SYS_WRITE0, text);
}

void platform_exit(int code) {
  /* SYS_EXIT_EXTENDED passes the exit status through to qemu's own exit code. */
  const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)code};
  semihost_call(SYS_EXIT_EXTENDED, block);
  for (;;) {
  }
}

/* GCC may emit calls to these for struct copies and zeroing loops. */
void* memcpy(void* dst, const void* src, size_t n) {
  unsigned char* d = (unsigned char*)dst;
  const unsigned char* s = (const unsigned char*)src;
  while (n--) *d++ = *s++;
  return dst;
}
void* memset(void* dst, int c, size_t n) {
  unsigned char* d = (unsigned char*)dst;
  while (n--) *d++ = (unsigned char)c;
  return dst;
}

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int selftest_main(void);

void hand_reset_handler(void) {
  uint32_t* src = &_sidata;
  uint32_t* dst;
  for (dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  platform_exit(selftest_main());
}

static void fault_handler(void) {
  platform_write("FAULT\n");
  platform_exit(3);
}

/* Cortex-M3 vector table: initial stack pointer, reset, NMI, HardFault, MemManage, BusFault,
 * UsageFault. The test image uses no interrupts. A union keeps the stack address and the handlers
 * apart without a pointer conversion that ISO C forbids. */
typedef union {
  uint32_t* stack;
  void (*handler)(void);
} vector_entry;

__attribute__((section(".isr_vector"), used)) static const vector_entry vector_table[] = {
    {.stack = &_estack},        {.handler = hand_reset_handler}, {.handler = fault_handler},
    {.handler = fault_handler}, {.handler = fault_handler},      {.handler = fault_handler},
    {.handler = fault_handler}};
