#include <cstdio>

#include "app/commands.hpp"

namespace stride::app {

int cmd_bench(const std::vector<std::string>&) {
  std::fprintf(stderr, "stride bench: not built yet\n");
  return 2;
}

}  // namespace stride::app
