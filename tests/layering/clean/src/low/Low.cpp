#include "taws/low/Low.h"

int low_value() {
  return 1;
}
