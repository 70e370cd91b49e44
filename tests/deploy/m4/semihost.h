/* ARM semihosting (the debugger-call interface QEMU serves with -semihosting): text out
   and exit with a status, nothing else, so the test programs need no C library I/O. */
#ifndef SEMIHOST_H
#define SEMIHOST_H

/* Writes a NUL-terminated string to the host's standard output. */
void semihost_write(const char *text);

/* Ends the emulation with `status` as QEMU's exit code (0 = success). */
void semihost_exit(int status) __attribute__((noreturn));

#endif
