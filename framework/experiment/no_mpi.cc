// Built without MPI (CMake found none): an experiment runs in one process.
// Started by mpirun all the same, every rank would run every run and write
// the same files: that is refused, saying why.
#include <cstdlib>
#include <string>

#include "cgda/error.h"
#include "cgda/experiment.h"

namespace cgda::experiment {

std::unique_ptr<Spread> spread_over_mpi(int*, char***) {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* size = std::getenv(name); size != nullptr && std::string(size) != "1")
      throw Error(std::string("started by an MPI launcher (") + name + "=" + size +
                  ") but built without MPI: install libopenmpi-dev (scripts/install-deps.sh) and configure again");
  return nullptr;
}

bool built_with_mpi() { return false; }

}  // namespace cgda::experiment
