#include "ui/transport.h"

#include <algorithm>
#include <cmath>

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QStyle>
#include <QTimer>
#include <QToolButton>

namespace heed::ui {
namespace {

constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0};

}  // namespace

Transport::Transport(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 2, 6, 2);
  const auto button = [this, layout](QStyle::StandardPixmap icon, const QString& tip) {
    auto* b = new QToolButton(this);
    b->setIcon(style()->standardIcon(icon));
    b->setToolTip(tip);
    b->setAutoRaise(true);
    layout->addWidget(b);
    return b;
  };
  back_ = button(QStyle::SP_MediaSkipBackward, tr("One frame back (Left)"));
  play_ = button(QStyle::SP_MediaPause, tr("Play / pause (Space)"));
  forward_ = button(QStyle::SP_MediaSkipForward, tr("One frame forward (Right)"));
  connect(back_, &QToolButton::clicked, this, &Transport::StepBack);
  connect(play_, &QToolButton::clicked, this, &Transport::TogglePlay);
  connect(forward_, &QToolButton::clicked, this, &Transport::StepForward);

  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setToolTip(tr("Scrub through the frames processed so far (Home / End: first / newest)"));
  slider_->setRange(0, 0);
  layout->addWidget(slider_, 1);
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    if (v == frame_) return;
    SetPlaying(false);
    Seek(v);
  });

  speed_box_ = new QComboBox(this);
  for (double s : kSpeeds) speed_box_->addItem(QString("%1x").arg(s), s);
  speed_box_->setCurrentIndex(2);
  speed_box_->setToolTip(tr("Playback speed ([ slower, ] faster)"));
  connect(speed_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int i) { speed_ = speed_box_->itemData(i).toDouble(); });
  layout->addWidget(speed_box_);

  demonstration_ = new QPushButton(tr("End demonstration"), this);
  demonstration_->setObjectName("demonstration_button");
  demonstration_->setToolTip(tr("End the live demonstration and review it, or start the next one (F5)"));
  demonstration_->setAutoDefault(false);
  demonstration_->hide();
  layout->addWidget(demonstration_);
  again_ = new QPushButton(tr("Demonstrate again"), this);
  again_->setObjectName("again_button");
  again_->setToolTip(
      tr("Show the same task once more: the scenario's next repetition (another seed), or the "
         "next demonstration in front of the cameras"));
  again_->setAutoDefault(false);
  again_->hide();
  layout->addWidget(again_);
  combine_ = new QPushButton(tr("Combine"), this);
  combine_->setObjectName("combine_button");
  combine_->setToolTip(
      tr("Vote today's demonstrations of this task into one (docs/consensus.md): each step "
         "with its agreement, a question wherever they disagree"));
  combine_->setAutoDefault(false);
  combine_->hide();
  layout->addWidget(combine_);

  position_ = new QLabel(this);
  position_->setToolTip(tr("Frame on screen / newest processed frame, and its time"));
  position_->setMinimumWidth(position_->fontMetrics().horizontalAdvance("frame 00000 / 00000   000.00 s"));
  layout->addWidget(position_);

  timer_ = new QTimer(this);
  timer_->setInterval(33);
  connect(timer_, &QTimer::timeout, this, &Transport::Tick);
  timer_->start();
  clock_.start();
  UpdateWidgets();
}

void Transport::SetAvailable(int first, int newest) {
  first_ = first;
  newest_ = newest;
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(first_, std::max(first_, newest_));
  }
  if (frame_ < 0 && newest_ >= first_) Seek(first_);
  UpdateWidgets();
}

void Transport::SetFps(double fps) {
  fps_ = fps > 0 ? fps : 30.0;
  UpdateWidgets();
}

void Transport::Seek(int frame) {
  if (newest_ < first_) return;
  frame = std::clamp(frame, first_, newest_);
  play_position_ = frame;
  if (frame == frame_) return;
  frame_ = frame;
  UpdateWidgets();
  emit FrameChanged(frame_);
}

void Transport::SetPlaying(bool playing) {
  if (playing == playing_) return;
  playing_ = playing;
  play_position_ = frame_;
  clock_.restart();
  UpdateWidgets();
  emit PlayingChanged(playing_);
}

void Transport::SetSpeed(double speed) {
  int best = 0;
  for (int i = 0; i < speed_box_->count(); ++i) {
    if (std::abs(speed_box_->itemData(i).toDouble() - speed) <
        std::abs(speed_box_->itemData(best).toDouble() - speed)) {
      best = i;
    }
  }
  speed_box_->setCurrentIndex(best);
}

void Transport::Tick() {
  const double dt_s = clock_.restart() / 1000.0;
  if (!playing_ || newest_ < first_) return;
  // The clock never runs ahead of what has been processed: at the newest
  // frame, playback waits for the pipeline (live).
  play_position_ = std::min<double>(play_position_ + dt_s * fps_ * speed_, newest_);
  const int frame = static_cast<int>(std::floor(play_position_));
  if (frame != frame_) {
    const double keep = play_position_;
    Seek(frame);
    play_position_ = keep;
  }
}

void Transport::UpdateWidgets() {
  // Only when it changes: the style makes the icon afresh (its pixmaps
  // loaded) at each call, and this runs for every batch of new frames.
  if (icon_playing_ != static_cast<int>(playing_)) {
    play_->setIcon(style()->standardIcon(playing_ ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
    icon_playing_ = playing_;
  }
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(std::max(frame_, first_));
  }
  if (frame_ < 0) {
    position_->setText(tr("no frames yet"));
  } else {
    position_->setText(
        QString("frame %1 / %2   %3 s").arg(frame_).arg(newest_).arg(frame_ / fps_, 0, 'f', 2));
  }
}

}  // namespace heed::ui
