/* The harness's own check: prints, computes in single and double precision, exits 0. */
#include "semihost.h"

static volatile float f_in = 1.5f;
static volatile double d_in = 2.25;
static int counter = 7; /* in .data: checks the copy */
static int zeroed;      /* in .bss: checks the clear */

int main(void)
{
    float f = f_in * f_in + 0.25f;   /* 2.5 on the FPU */
    double d = d_in * d_in - 0.0625; /* 5.0 in software floating point */
    semihost_write("hello from the Cortex-M4F\n");
    return (f == 2.5f && d == 5.0 && counter == 7 && zeroed == 0) ? 0 : 1;
}
