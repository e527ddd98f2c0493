#include "taws/low/Low.h"

#include "taws/high/High.h"  // the upward edge the check must refuse

int low_value() {
  return 1;
}
