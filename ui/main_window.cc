#include "ui/main_window.h"

namespace heed::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("Heed teaching station"));
}

MainWindow::~MainWindow() = default;

}  // namespace heed::ui
