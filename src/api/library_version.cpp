// The one source of the shared libpgdvio; everything else comes from the project's libraries.
#include "pgdvio/version.hpp"

namespace pgdvio {

const char* library_version() { return PGDVIO_VERSION_STRING; }

}  // namespace pgdvio
