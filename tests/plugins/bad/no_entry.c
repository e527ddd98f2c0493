/* A shared object that is no taws plugin: it defines no taws_plugin_entry
 * (only a look-alike, which the export map hides anyway). */
#include <taws/plugin.h>

TAWS_PLUGIN_EXPORT int taws_plugin_main(void);
int taws_plugin_main(void) {
  return 0;
}
