#pragma once
// Confusion matrix over a ClassList and the scores derived from it.
//
// Rows are true classes, columns predicted classes, both in ClassList order, plus one extra
// last column "no prediction" for elements or pixels whose predicted label is unknown or not in
// the list: they count against recall and accuracy but against no class's precision.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reefmap/core/class_list.h"

namespace reefmap {

class ConfusionMatrix {
 public:
  ConfusionMatrix() = default;
  explicit ConfusionMatrix(std::size_t num_classes)
      : num_classes_(num_classes), counts_(num_classes * (num_classes + 1), 0.0) {}

  std::size_t num_classes() const { return num_classes_; }
  // Column index of "no prediction".
  std::size_t no_prediction() const { return num_classes_; }

  // Adds `weight` (1 per element/pixel, or an area) to (true_index, predicted_index);
  // predicted_index may be no_prediction().
  void Add(std::size_t true_index, std::size_t predicted_index, double weight = 1.0) {
    counts_[true_index * (num_classes_ + 1) + predicted_index] += weight;
  }
  double At(std::size_t true_index, std::size_t predicted_index) const {
    return counts_[true_index * (num_classes_ + 1) + predicted_index];
  }
  void Merge(const ConfusionMatrix& other);

  double RowSum(std::size_t true_index) const;        // includes "no prediction"
  double ColumnSum(std::size_t predicted_index) const;
  double Total() const;

 private:
  std::size_t num_classes_ = 0;
  std::vector<double> counts_;  // row-major, num_classes × (num_classes + 1)
};

struct ClassScores {
  double support = 0.0;    // row sum: true weight of the class
  double predicted = 0.0;  // column sum: weight predicted as the class
  double precision = 0.0;  // TP / predicted (NaN when nothing was predicted as the class)
  double recall = 0.0;     // TP / support (NaN when the class is absent from the ground truth)
  double iou = 0.0;        // TP / (support + predicted − TP) (NaN when both are 0)
  // The counts the ratios come from, so that a precision or recall of exactly 1 can be told
  // apart from an empty denominator: FP = predicted − TP, FN = support − TP.
  double false_positive = 0.0;
  double false_negative = 0.0;
};

struct ClassificationScores {
  ConfusionMatrix confusion;
  std::vector<ClassScores> per_class;  // ClassList order
  double total = 0.0;                  // evaluated weight (elements, pixels or m²)
  double accuracy = 0.0;               // trace / total (NaN when total = 0)
  double mean_iou = 0.0;               // mean IoU over classes with support > 0 (NaN: none)
  std::size_t num_classes_in_gt = 0;   // classes with support > 0
};

ClassificationScores ScoreConfusion(const ConfusionMatrix& confusion);

// Dense index of every class id (id → position in `classes`), -1 for ids not in the list; sized
// IdSpan() so lookups of ids beyond it must be range-checked by the caller (LookupClassIndex).
std::vector<int> ClassIndexTable(const ClassList& classes);
inline int LookupClassIndex(const std::vector<int>& table, std::uint16_t id) {
  return id < table.size() ? table[id] : -1;
}

}  // namespace reefmap
