/* Output and exit for the self-test program: semihosting on the Cortex-M3 (platform_semihost.c),
 * stdio on the host (platform_host.c). */
#ifndef HAND_EXAMPLE_PLATFORM_H
#define HAND_EXAMPLE_PLATFORM_H

void platform_write(const char* text); /* NUL-terminated text */
void platform_exit(int code);          /* does not return */

#endif
