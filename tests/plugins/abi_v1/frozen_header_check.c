/* Compiled into every plugin of this folder: fails the build when
 * <taws/plugin.h> resolves to the current SDK header instead of the frozen
 * version-1 copy next to this file. */
#include <taws/plugin.h>

#ifdef TAWS_SCORE_PRIMITIVES_VERSION
#error "tests/plugins/abi_v1 must build against its frozen taws/plugin.h, not sdk/include"
#endif

/* ISO C wants at least one declaration in a translation unit. */
typedef int taws_abi_v1_frozen_header_check;
