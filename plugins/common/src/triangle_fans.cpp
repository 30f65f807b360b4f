#include <delone_common/triangle_fans.hpp>

#include <algorithm>
#include <iterator>

namespace delone {
namespace {

bool contains(const std::array<uint32_t, 3>& c, uint32_t v) {
  return c[0] == v || c[1] == v || c[2] == v;
}

} // namespace

TriangleFans::TriangleFans(std::vector<uint32_t>& triangles, size_t vertex_count)
    : triangles_(triangles), fans_(vertex_count), alive_(triangles.size() / 3, 1) {
  for (uint32_t t = 0; t < alive_.size(); ++t)
    for (int j = 0; j < 3; ++j)
      fans_[triangles_[3 * t + j]].push_back(t);
}

uint32_t TriangleFans::across(uint32_t t, uint32_t a, uint32_t b) const {
  for (uint32_t f : fans_[a])
    if (f != t && contains(corners(f), b)) return f;
  return kNone;
}

size_t TriangleFans::edge_uses(uint32_t a, uint32_t b) const {
  return size_t(
      std::count_if(fans_[a].begin(), fans_[a].end(), [&](uint32_t f) { return contains(corners(f), b); }));
}

std::vector<uint32_t> TriangleFans::ring(uint32_t v) const {
  std::vector<uint32_t> r;
  for (uint32_t t : fans_[v])
    for (uint32_t q : corners(t))
      if (q != v) r.push_back(q);
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end()), r.end());
  return r;
}

std::optional<TriangleFans::Diamond> TriangleFans::diamond(uint32_t t, int j) const {
  const auto v = corners(t);
  Diamond q;
  q.t = t, q.a = v[size_t(j)], q.b = v[size_t(j + 1) % 3], q.c = v[size_t(j + 2) % 3];
  q.u = across(t, q.a, q.b);
  if (q.u == kNone || edge_uses(q.a, q.b) != 2) return std::nullopt;
  const auto w = corners(q.u);
  for (int k = 0; k < 3; ++k) {
    if (w[size_t(k)] == q.b && w[size_t(k + 1) % 3] == q.a) {
      q.d = w[size_t(k + 2) % 3];
      return q;
    }
  }
  return std::nullopt; // u runs the edge the same way: the two disagree in orientation
}

std::optional<TriangleFans::Diamond> TriangleFans::diamond_of_edge(uint32_t a, uint32_t b) const {
  for (uint32_t t : fans_[a]) {
    const auto v = corners(t);
    for (int j = 0; j < 3; ++j)
      if (v[size_t(j)] == a && v[size_t(j + 1) % 3] == b) return diamond(t, j);
  }
  return std::nullopt;
}

void TriangleFans::flip(const Diamond& q) {
  for (uint32_t v : {q.a, q.b, q.c, q.d})
    save_fan(v);
  save_triangle(q.t), save_triangle(q.u);
  set(q.t, q.a, q.d, q.c);
  set(q.u, q.d, q.b, q.c);
  unfan(q.a, q.u), unfan(q.b, q.t);
  fans_[q.c].push_back(q.u), fans_[q.d].push_back(q.t);
}

uint32_t TriangleFans::split(const Diamond& q) {
  for (uint32_t v : {q.a, q.b, q.c, q.d})
    save_fan(v);
  save_triangle(q.t), save_triangle(q.u);
  const uint32_t m = uint32_t(fans_.size()), t2 = uint32_t(alive_.size()), u2 = t2 + 1;
  triangles_.resize(triangles_.size() + 6);
  alive_.insert(alive_.end(), {1, 1});
  set(q.t, q.a, m, q.c), set(t2, m, q.b, q.c), set(q.u, q.b, m, q.d), set(u2, m, q.a, q.d);
  *std::find(fans_[q.a].begin(), fans_[q.a].end(), q.u) = u2;
  *std::find(fans_[q.b].begin(), fans_[q.b].end(), q.t) = t2;
  fans_[q.c].push_back(t2), fans_[q.d].push_back(u2);
  fans_.push_back({q.t, t2, q.u, u2});
  return m;
}

std::optional<TriangleFans::Collapse> TriangleFans::collapse_candidate(uint32_t keep, uint32_t gone) const {
  Collapse q;
  q.keep = keep, q.gone = gone;
  for (uint32_t f : fans_[keep]) {
    const auto c = corners(f);
    if (!contains(c, gone)) continue;
    q.shared.push_back(f);
    for (uint32_t x : c)
      if (x != keep && x != gone) q.apexes.push_back(x);
  }
  const std::vector<uint32_t> rk = ring(keep), rg = ring(gone);
  std::vector<uint32_t> common;
  std::set_intersection(rk.begin(), rk.end(), rg.begin(), rg.end(), std::back_inserter(common));
  std::sort(q.apexes.begin(), q.apexes.end());
  if (common != q.apexes || q.apexes.empty() || q.apexes.size() > 2) return std::nullopt;
  if (fans_[keep].size() + fans_[gone].size() < 2 * q.shared.size() + 3) return std::nullopt;
  for (uint32_t s : {keep, gone})
    for (uint32_t f : fans_[s])
      if (std::find(q.shared.begin(), q.shared.end(), f) == q.shared.end() &&
          std::find(q.merged.begin(), q.merged.end(), f) == q.merged.end())
        q.merged.push_back(f);
  std::set_union(rk.begin(), rk.end(), rg.begin(), rg.end(), std::back_inserter(q.region));
  return q;
}

void TriangleFans::collapse(const Collapse& q) {
  save_fan(q.keep), save_fan(q.gone);
  for (uint32_t a : q.apexes)
    save_fan(a);
  for (uint32_t f : q.merged) {
    save_triangle(f);
    for (int i = 0; i < 3; ++i)
      if (triangles_[3 * f + i] == q.gone) triangles_[3 * f + i] = q.keep;
  }
  for (uint32_t f : q.shared) {
    if (recording_) old_alive_.push_back({f, alive_[f]});
    alive_[f] = 0;
  }
  for (uint32_t a : q.apexes)
    for (uint32_t f : q.shared)
      if (auto it = std::find(fans_[a].begin(), fans_[a].end(), f); it != fans_[a].end()) fans_[a].erase(it);
  fans_[q.keep] = q.merged;
  fans_[q.gone].clear();
}

void TriangleFans::begin() {
  commit();
  recording_ = true;
  saved_vertices_ = fans_.size(), saved_triangles_ = alive_.size();
}

void TriangleFans::commit() {
  recording_ = false;
  old_triangles_.clear(), old_alive_.clear(), old_fans_.clear();
}

void TriangleFans::undo() {
  if (!recording_) return;
  // In reverse, so that what was saved first (the state at begin) is what stays.
  for (auto it = old_fans_.rbegin(); it != old_fans_.rend(); ++it)
    fans_[it->first] = std::move(it->second);
  for (auto it = old_alive_.rbegin(); it != old_alive_.rend(); ++it)
    alive_[it->first] = it->second;
  for (auto it = old_triangles_.rbegin(); it != old_triangles_.rend(); ++it)
    std::copy(it->second.begin(), it->second.end(), triangles_.begin() + 3 * it->first);
  fans_.resize(saved_vertices_);
  alive_.resize(saved_triangles_);
  triangles_.resize(3 * saved_triangles_);
  commit();
}

void TriangleFans::save_triangle(uint32_t t) {
  if (recording_ && t < saved_triangles_) old_triangles_.push_back({t, corners(t)});
}

void TriangleFans::save_fan(uint32_t v) {
  if (recording_ && v < saved_vertices_) old_fans_.push_back({v, fans_[v]});
}

void TriangleFans::set(uint32_t t, uint32_t x, uint32_t y, uint32_t z) {
  triangles_[3 * t] = x, triangles_[3 * t + 1] = y, triangles_[3 * t + 2] = z;
}

void TriangleFans::unfan(uint32_t v, uint32_t t) {
  fans_[v].erase(std::find(fans_[v].begin(), fans_[v].end(), t));
}

} // namespace delone
