#pragma once

#include <QWidget>

#include "engine/pipeline/pipeline.h"

class QDoubleSpinBox;
class QLabel;

namespace heed::ui {

// The recognition parameters a teacher may try: alpha and gamma of the
// TRV (eq. 1), the relevance threshold, and epsilon of eq. (2), with the
// paper's values as defaults (RelevanceOptions, HammerOptions). A change
// (a value entered, or the defaults restored) emits ParametersChanged once;
// the window then decides the recorded demonstration again.
class ParametersPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ParametersPanel(QWidget* parent = nullptr);

  // Shows the values of `options`.
  void SetOptions(const PipelineOptions& options);
  // `base` with the panel's values.
  PipelineOptions Apply(PipelineOptions base) const;
  // A line under the fields: what the last re-decision changed.
  void SetResult(const QString& text);

  double alpha() const;
  double gamma() const;
  double threshold() const;
  double epsilon() const;
  void SetValues(double alpha, double gamma, double threshold, double epsilon);

 public slots:
  void RestoreDefaults();

 signals:
  void ParametersChanged();

 private:
  QDoubleSpinBox* alpha_ = nullptr;
  QDoubleSpinBox* gamma_ = nullptr;
  QDoubleSpinBox* threshold_ = nullptr;
  QDoubleSpinBox* epsilon_ = nullptr;
  QLabel* result_ = nullptr;
};

}  // namespace heed::ui
