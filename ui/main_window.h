#pragma once

#include <QMainWindow>

namespace heed::ui {

// The teaching station's main window: both camera views, TRV bars, the
// confidence plot, the task review and the transport (issue 10).
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;
};

}  // namespace heed::ui
