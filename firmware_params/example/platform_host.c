/* Host build of the self-test: the same program, printing through stdio. */
#include <stdio.h>
#include <stdlib.h>

#include "platform.h"

void platform_write(const char* text) {
  fputs(text, stdout);
}

void platform_exit(int code) {
  fflush(stdout);
  exit(code);
}

int selftest_main(void);

int main(void) {
  return selftest_main();
}
