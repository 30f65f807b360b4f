// What a delone_mesh handle points at: the mesh data plus the cached surface oracle.
#pragma once

#include <delone_formats/mesh_data.hpp>

#include <memory>
#include <mutex>

struct RTCDeviceTy;

namespace delone {
class SurfaceOracle;
}

struct delone_mesh_t {
  delone::MeshData data;
  // The oracle is built once per mesh and device, shared by every run, and dropped by any
  // mutation of the mesh.
  std::mutex oracle_mutex;
  std::shared_ptr<delone::SurfaceOracle> oracle;

  void mutated() {
    std::lock_guard<std::mutex> lock(oracle_mutex);
    oracle.reset();
  }
};
