// termios2 / BOTHER: any integer baud rate. This file must not include <termios.h> (glibc's
// struct termios clashes with the kernel's in <asm/termbits.h>).
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cerrno>

namespace stride::hw {

int set_tty_baud_termios2(int fd, int baud) noexcept {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) return errno;
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD);
  t.c_cflag |= BOTHER;
  t.c_ispeed = static_cast<speed_t>(baud);
  t.c_ospeed = static_cast<speed_t>(baud);
  // Input speed given explicitly (not "same as output", IBSHIFT 0 with B0).
  t.c_cflag &= ~static_cast<tcflag_t>(CBAUD << IBSHIFT);
  t.c_cflag |= static_cast<tcflag_t>(BOTHER << IBSHIFT);
  if (ioctl(fd, TCSETS2, &t) != 0) return errno;
  return 0;
}

}  // namespace stride::hw
