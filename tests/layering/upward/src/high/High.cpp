#include "taws/high/High.h"

#include "taws/low/Low.h"

int high_value() {
  return low_value() + 1;
}
