/* SPDX-License-Identifier: Apache-2.0 */
/* Exits 0 when this kernel lets us open a PF_CAN raw socket (the vcan harness then runs the tests
   natively instead of inside QEMU), 1 otherwise. */
#include <linux/can.h>
#include <linux/can/raw.h>
#include <stdio.h>
#include <string.h>
#include <errno.h>
#include <sys/socket.h>
#include <unistd.h>

int main(void) {
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    printf("no PF_CAN: %s\n", strerror(errno));
    return 1;
  }
  close(s);
  printf("PF_CAN available\n");
  return 0;
}
