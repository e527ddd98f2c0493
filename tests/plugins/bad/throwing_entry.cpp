// A plugin whose entry point lets a C++ exception escape across the C
// boundary, which the SDK forbids; the host must refuse the library, not die.
#include <taws/plugin.h>

#include <stdexcept>

extern "C" TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query*,
                                                            const taws_plugin_library** library) {
  *library = nullptr;
  throw std::runtime_error("thrown from taws_plugin_entry");
}
