#include "ui/parameters_panel.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

namespace heed::ui {

ParametersPanel::ParametersPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  outer->addLayout(form);
  const auto field = [this, form](const QString& label, double min, double max, double step, int decimals,
                                  const QString& tip) {
    auto* box = new QDoubleSpinBox(this);
    box->setRange(min, max);
    box->setSingleStep(step);
    box->setDecimals(decimals);
    box->setKeyboardTracking(false);  // one change per value entered, not per digit
    box->setToolTip(tip);
    form->addRow(label, box);
    connect(box, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this] { emit ParametersChanged(); });
    return box;
  };
  alpha_ = field(tr("α (TRV gain)"), 0.1, 1000, 1, 2,
                 tr("alpha of eq. (1): how fast a block's TRV grows with the motion saliency over it "
                    "(paper: 10)"));
  gamma_ = field(tr("γ (TRV decay)"), 0.0001, 1, 0.005, 4,
                 tr("gamma of eq. (1): the TRV's decay per frame (paper: 0.02)"));
  threshold_ = field(tr("TRV threshold"), 0.01, 1000, 1, 2,
                     tr("A block whose TRV is over this is relevant: HAMMER considers it (paper: 10)"));
  epsilon_ = field(tr("ε (confidence floor)"), 0, 1000, 1, 2,
                   tr("epsilon of eq. (2): confidences under it are reported as 0 (paper: 10)"));
  auto* defaults = new QPushButton(tr("Paper defaults"), this);
  defaults->setToolTip(tr("alpha 10, gamma 0.02, threshold 10, epsilon 10 (Lee et al. 2009)"));
  connect(defaults, &QPushButton::clicked, this, &ParametersPanel::RestoreDefaults);
  outer->addWidget(defaults);
  result_ = new QLabel(this);
  result_->setWordWrap(true);
  result_->setToolTip(tr("What the last re-decision with these parameters changed"));
  outer->addWidget(result_);
  outer->addStretch(1);
  SetOptions(PipelineOptions{});
}

void ParametersPanel::SetValues(double alpha, double gamma, double threshold, double epsilon) {
  {
    const QSignalBlocker b1(alpha_), b2(gamma_), b3(threshold_), b4(epsilon_);
    alpha_->setValue(alpha);
    gamma_->setValue(gamma);
    threshold_->setValue(threshold);
    epsilon_->setValue(epsilon);
  }
  emit ParametersChanged();
}

void ParametersPanel::SetOptions(const PipelineOptions& options) {
  const QSignalBlocker b1(alpha_), b2(gamma_), b3(threshold_), b4(epsilon_);
  alpha_->setValue(options.relevance.alpha);
  gamma_->setValue(options.relevance.gamma);
  threshold_->setValue(options.relevance.threshold);
  epsilon_->setValue(options.hammer.epsilon);
}

PipelineOptions ParametersPanel::Apply(PipelineOptions base) const {
  base.relevance.alpha = alpha();
  base.relevance.gamma = gamma();
  base.relevance.threshold = threshold();
  base.hammer.epsilon = epsilon();
  return base;
}

void ParametersPanel::RestoreDefaults() {
  const PipelineOptions paper;
  SetValues(paper.relevance.alpha, paper.relevance.gamma, paper.relevance.threshold, paper.hammer.epsilon);
}

void ParametersPanel::SetResult(const QString& text) { result_->setText(text); }

double ParametersPanel::alpha() const { return alpha_->value(); }
double ParametersPanel::gamma() const { return gamma_->value(); }
double ParametersPanel::threshold() const { return threshold_->value(); }
double ParametersPanel::epsilon() const { return epsilon_->value(); }

}  // namespace heed::ui
