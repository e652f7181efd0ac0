#pragma once

#include <QElapsedTimer>
#include <QWidget>

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;
class QTimer;
class QToolButton;

namespace heed::ui {

// The transport of the teaching station: play / pause, one frame either
// way, a scrub slider over the frames processed so far, the playback speed,
// and the frame number and time on screen. It owns the playback clock: while
// playing, the frame on screen advances at speed x the source's frame rate,
// never past the newest processed frame, so at 1x it follows a live source
// as it is processed. Every change of the frame on screen is one
// FrameChanged signal; the window seeks its views to it.
class Transport : public QWidget {
  Q_OBJECT

 public:
  explicit Transport(QWidget* parent = nullptr);

  // The frames that can be shown: first..newest (newest -1 = none yet).
  void SetAvailable(int first, int newest);
  // The source's frame rate, for time on screen and playback (default 30).
  void SetFps(double fps);
  // Shows `frame` (clamped to what is available) and emits FrameChanged if
  // it changed.
  void Seek(int frame);
  void SetPlaying(bool playing);
  // Playback speed (0.25 .. 4; default 1).
  void SetSpeed(double speed);

  int frame() const { return frame_; }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }
  int newest() const { return newest_; }
  // Start / End demonstration (a live source's, which never ends by
  // itself): hidden until the window shows it; clicked is the window's to
  // connect.
  QPushButton* demonstration_button() const { return demonstration_; }
  // After a review (issue 27): the same task demonstrated again, and the
  // day's demonstrations of it combined; hidden until the window shows
  // them (MainWindow::DemonstrateAgain, MainWindow::Combine).
  QPushButton* again_button() const { return again_; }
  QPushButton* combine_button() const { return combine_; }

 public slots:
  void TogglePlay() { SetPlaying(!playing_); }
  void StepForward() {
    SetPlaying(false);
    Seek(frame_ + 1);
  }
  void StepBack() {
    SetPlaying(false);
    Seek(frame_ - 1);
  }
  void ToFirst() {
    SetPlaying(false);
    Seek(first_);
  }
  void ToNewest() { Seek(newest_); }

 signals:
  void FrameChanged(int frame);
  void PlayingChanged(bool playing);

 private:
  void Tick();
  void UpdateWidgets();

  QToolButton* play_ = nullptr;
  QToolButton* back_ = nullptr;
  QToolButton* forward_ = nullptr;
  QSlider* slider_ = nullptr;
  QComboBox* speed_box_ = nullptr;
  QLabel* position_ = nullptr;
  QPushButton* demonstration_ = nullptr;
  QPushButton* again_ = nullptr;
  QPushButton* combine_ = nullptr;
  QTimer* timer_ = nullptr;
  QElapsedTimer clock_;
  int first_ = 0;
  int newest_ = -1;
  int frame_ = -1;
  // Fractional frames accumulated by the playback clock.
  double play_position_ = 0;
  bool playing_ = true;
  // What the play button's icon shows: 1 playing, 0 paused, -1 none yet.
  int icon_playing_ = -1;
  double speed_ = 1.0;
  double fps_ = 30.0;
};

}  // namespace heed::ui
