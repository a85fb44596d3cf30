#include <pmorph/version.h>

#include <iostream>

int main() {
  std::cout << "consumer linked against pmorph " << pmorph::version() << '\n';
  return 0;
}
