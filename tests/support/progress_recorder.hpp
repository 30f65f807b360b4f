// Records what a run reports through its progress callback: the stages in order (each once
// per stretch) and whether the fraction never went back.
#pragma once

#include <delone/delone.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace delone::test {

struct ProgressRecorder {
  std::vector<std::string> stages;
  double last = 0;
  bool monotone = true;

  bool saw(const std::string& stage) const {
    return std::find(stages.begin(), stages.end(), stage) != stages.end();
  }
  // A callback that records and never cancels; the recorder must outlive the run.
  auto callback() {
    return [this](double f, const char* stage) {
      if (stages.empty() || stages.back() != stage) stages.push_back(stage);
      monotone = monotone && f >= last - 1e-12;
      last = f;
      return false;
    };
  }
};

} // namespace delone::test
