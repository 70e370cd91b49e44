/* Target main for an exported controller's test vectors: the replay's report goes out
   through semihosting and its verdict becomes QEMU's exit status. */
#include "l1_ctrl_vectors.h"
#include "semihost.h"

int main(void)
{
    return l1_ctrl_run_vectors(semihost_write) == 0 ? 0 : 1;
}
