#include "semihost.h"

/* Operation numbers of the semihosting specification (ARM DUI 0471, "Semihosting"). */
enum { SYS_WRITE0 = 0x04, SYS_EXIT_EXTENDED = 0x20 };
/* ADP_Stopped_ApplicationExit: the reason code for a normal exit. */
#define ADP_APPLICATION_EXIT 0x20026u

static int semihost_call(int op, const void *arg)
{
    /* The call is `bkpt 0xab` with the operation in r0 and its argument block in r1. */
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write(const char *text)
{
    (void)semihost_call(SYS_WRITE0, text);
}

void semihost_exit(int status)
{
    /* SYS_EXIT_EXTENDED takes a block (reason, status) and QEMU exits with `status`; the
       plain 32-bit SYS_EXIT passes the reason alone and can only say 0 or 1. */
    static unsigned int block[2];
    block[0] = ADP_APPLICATION_EXIT;
    block[1] = (unsigned int)status;
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    for (;;) {
    }
}
