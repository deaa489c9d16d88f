#include "reefmap/eval/semantics/confusion_matrix.h"

#include <cassert>
#include <limits>

namespace reefmap {

void ConfusionMatrix::Merge(const ConfusionMatrix& other) {
  assert(other.num_classes_ == num_classes_);
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
}

double ConfusionMatrix::RowSum(std::size_t true_index) const {
  double sum = 0.0;
  for (std::size_t p = 0; p <= num_classes_; ++p) sum += At(true_index, p);
  return sum;
}

double ConfusionMatrix::ColumnSum(std::size_t predicted_index) const {
  double sum = 0.0;
  for (std::size_t t = 0; t < num_classes_; ++t) sum += At(t, predicted_index);
  return sum;
}

double ConfusionMatrix::Total() const {
  double sum = 0.0;
  for (double c : counts_) sum += c;
  return sum;
}

ClassificationScores ScoreConfusion(const ConfusionMatrix& confusion) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto ratio = [nan](double num, double den) { return den > 0.0 ? num / den : nan; };
  ClassificationScores scores;
  scores.confusion = confusion;
  scores.total = confusion.Total();
  double trace = 0.0, iou_sum = 0.0;
  for (std::size_t c = 0; c < confusion.num_classes(); ++c) {
    ClassScores s;
    const double tp = confusion.At(c, c);
    s.support = confusion.RowSum(c);
    s.predicted = confusion.ColumnSum(c);
    s.precision = ratio(tp, s.predicted);
    s.recall = ratio(tp, s.support);
    s.iou = ratio(tp, s.support + s.predicted - tp);
    s.false_positive = s.predicted - tp;
    s.false_negative = s.support - tp;
    trace += tp;
    if (s.support > 0.0) {
      iou_sum += s.iou;
      ++scores.num_classes_in_gt;
    }
    scores.per_class.push_back(s);
  }
  scores.accuracy = ratio(trace, scores.total);
  scores.mean_iou = ratio(iou_sum, static_cast<double>(scores.num_classes_in_gt));
  return scores;
}

std::vector<int> ClassIndexTable(const ClassList& classes) {
  std::vector<int> table(classes.IdSpan(), -1);
  for (std::size_t i = 0; i < classes.size(); ++i) table[classes[i].id] = static_cast<int>(i);
  return table;
}

}  // namespace reefmap
