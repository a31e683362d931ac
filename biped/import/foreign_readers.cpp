#include "biped/import/foreign_readers.hpp"

namespace biped {

void registerForeignModelReaders() {
  registerForeignModelReader(".urdf", &readUrdf);
  registerForeignModelReader(".xml", &readMjcf);
}

}  // namespace biped
