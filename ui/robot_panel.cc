#include "ui/robot_panel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <QCheckBox>
#include <QFont>
#include <QFontMetrics>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QVBoxLayout>

namespace heed::ui {
namespace {

QString Q(const std::string& s) { return QString::fromStdString(s); }

constexpr char kUrlKey[] = "robot/url";

const QColor kOkColour(0x1b, 0x7a, 0x2e);
const QColor kFailColour(0xb0, 0x20, 0x20);
const QColor kBusyColour(0x1f, 0x5f, 0xa8);
const QColor kQuietColour(0x70, 0x70, 0x70);

// A colour per block id, the same on both desks.
QColor BlockColour(int id) {
  static const QColor palette[] = {
      QColor(0x4e, 0x79, 0xa7), QColor(0xf2, 0x8e, 0x2b), QColor(0x59, 0xa1, 0x4f), QColor(0xe1, 0x57, 0x59),
      QColor(0x76, 0xb7, 0xb2), QColor(0xb0, 0x7a, 0xa1), QColor(0xed, 0xc9, 0x48), QColor(0x9c, 0x75, 0x5f)};
  const int n = static_cast<int>(sizeof(palette) / sizeof(palette[0]));
  return palette[((id % n) + n) % n];
}

// The part of the table both drawings show (metres, table frame): the
// blocks of both desks with a margin around them, so blocks of 6 cm stay
// legible on a 1.2 m table; the whole table when no block has a position.
// One window for both, so the two drawings compare at a glance.
QRectF ViewWindow(const std::vector<const TaskDesk*>& desks) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  double table_w = 0.1, table_d = 0.1;
  for (const TaskDesk* desk : desks) {
    if (desk == nullptr) continue;
    table_w = std::max(table_w, desk->table_width_m);
    table_d = std::max(table_d, desk->table_depth_m);
    for (const DeskBlock& b : desk->blocks) {
      if (!b.has_position) continue;
      x0 = std::min(x0, b.x_m - b.size_m / 2);
      x1 = std::max(x1, b.x_m + b.size_m / 2);
      y0 = std::min(y0, b.y_m - b.size_m / 2);
      y1 = std::max(y1, b.y_m + b.size_m / 2);
    }
  }
  if (x0 > x1) return QRectF(-table_w / 2, -table_d / 2, table_w, table_d);
  constexpr double kMargin_m = 0.06;
  constexpr double kMinWidth_m = 0.3;
  constexpr double kMinDepth_m = 0.18;
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const double w = std::min(std::max(x1 - x0 + 2 * kMargin_m, kMinWidth_m), table_w);
  const double d = std::min(std::max(y1 - y0 + 2 * kMargin_m, kMinDepth_m), table_d);
  return QRectF(cx - w / 2, cy - d / 2, w, d);
}

// One desk, top down, in `area`, showing `view_m` of it: +x to the right and
// +y away from the teacher (up on screen), as the teacher faces the desk;
// blocks as squares of their edge, labelled with their id.
void PaintDesk(QPainter* p, const QRectF& area, const TaskDesk* desk, const QRectF& view_m,
               const QString& title, const QString& empty_text) {
  const QFontMetrics fm(p->font());
  p->setPen(QColor(0x30, 0x30, 0x30));
  const QRectF title_rect(area.left(), area.top(), area.width(), fm.height() + 2);
  p->drawText(title_rect, Qt::AlignLeft | Qt::AlignVCenter, title);
  const QRectF room = area.adjusted(0, fm.height() + 4, 0, 0);
  p->setPen(QPen(QColor(0xa0, 0xa0, 0xa0), 1));
  p->setBrush(QColor(0xfa, 0xfa, 0xfa));
  p->drawRect(room.adjusted(0.5, 0.5, -0.5, -0.5));
  if (desk == nullptr || desk->empty()) {
    p->setPen(kQuietColour);
    p->drawText(room.adjusted(6, 6, -6, -6), Qt::AlignCenter | Qt::TextWordWrap, empty_text);
    return;
  }
  const double scale = std::min((room.width() - 2) / view_m.width(), (room.height() - 2) / view_m.height());
  const QPointF centre = room.center();
  const auto to_screen = [&](double x_m, double y_m) {
    return QPointF(centre.x() + (x_m - view_m.center().x()) * scale,
                   centre.y() - (y_m - view_m.center().y()) * scale);
  };
  p->save();
  p->setClipRect(room.adjusted(1, 1, -1, -1));
  // The table top (its edges show when the window reaches them).
  const QPointF top_left = to_screen(-desk->table_width_m / 2, desk->table_depth_m / 2);
  const QPointF bottom_right = to_screen(desk->table_width_m / 2, -desk->table_depth_m / 2);
  p->setPen(QPen(QColor(0x8a, 0x73, 0x55), 1));
  p->setBrush(QColor(0xf3, 0xea, 0xdc));
  p->drawRect(QRectF(top_left, bottom_right));
  // The table markers, small and grey: they only show where the desk is.
  p->setBrush(QColor(0x60, 0x60, 0x60));
  p->setPen(Qt::NoPen);
  for (const DeskMarker& m : desk->markers) {
    const double s = std::max(m.size_m * scale, 3.0);
    const QPointF c = to_screen(m.x_m, m.y_m);
    p->drawRect(QRectF(c.x() - s / 2, c.y() - s / 2, s, s));
  }
  int unplaced = 0;
  QFont bold = p->font();
  bold.setBold(true);
  p->setFont(bold);
  for (const DeskBlock& b : desk->blocks) {
    if (!b.has_position) {
      ++unplaced;
      continue;
    }
    const double s = std::max(b.size_m * scale, 14.0);
    const QPointF c = to_screen(b.x_m, b.y_m);
    const QRectF square(c.x() - s / 2, c.y() - s / 2, s, s);
    p->setPen(QPen(BlockColour(b.id).darker(160), 1));
    p->setBrush(BlockColour(b.id));
    p->drawRect(square);
    p->setPen(Qt::white);
    p->drawText(square, Qt::AlignCenter, QString::number(b.id));
  }
  p->restore();
  // A 10 cm bar, bottom left, so distances read off the zoomed drawing.
  const double bar = 0.10 * scale;
  if (bar > 8 && bar < room.width() - 20) {
    const QPointF a(room.left() + 8, room.bottom() - 8);
    const QPointF b(a.x() + bar, a.y());
    p->setPen(QPen(QColor(0x50, 0x50, 0x50), 1));
    p->drawLine(a, b);
    p->drawLine(a, a - QPointF(0, 4));
    p->drawLine(b, b - QPointF(0, 4));
    p->drawText(QRectF(b.x() + 4, a.y() - fm.height(), 60, fm.height() + 2), Qt::AlignLeft | Qt::AlignVCenter,
                QObject::tr("10 cm"));
  }
  if (unplaced > 0) {
    p->setPen(kQuietColour);
    p->drawText(room.adjusted(6, 6, -6, -6), Qt::AlignCenter | Qt::TextWordWrap,
                QObject::tr("%n block(s) without a known position", nullptr, unplaced));
  }
}

}  // namespace

RobotLinkOptions RobotPanelOptions::DefaultLink() {
  RobotLinkOptions link;
  link.url = "ws://127.0.0.1:9090";
  return link;
}

bool RobotPanelOptions::Check(std::string* error) const {
  std::string why;
  if (!link.Check(&why)) {
    if (error) *error = "link." + why;
    return false;
  }
  return true;
}

DeskView::DeskView(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setToolTip(
      tr("Top view of the desk: where the demonstration left the blocks, and where the robot left them"));
}

void DeskView::SetDemonstrated(const TaskDesk& desk) {
  demonstrated_ = desk;
  has_demonstrated_ = true;
  update();
}

void DeskView::SetRobot(const TaskDesk* desk) {
  has_robot_ = desk != nullptr;
  robot_ = desk ? *desk : TaskDesk{};
  update();
}

void DeskView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.fillRect(rect(), palette().window());
  const double gap = 10;
  const double half = (width() - gap) / 2.0;
  const TaskDesk* demonstrated = has_demonstrated_ ? &demonstrated_ : nullptr;
  const TaskDesk* robot = has_robot_ ? &robot_ : nullptr;
  const QRectF view_m = ViewWindow({demonstrated, robot});
  PaintDesk(&p, QRectF(0, 0, half, height() - 1), demonstrated, view_m, tr("End of the demonstration"),
            tr("no demonstration yet"));
  PaintDesk(&p, QRectF(half + gap, 0, half - 1, height() - 1), robot, view_m, tr("Robot's final desk"),
            tr("not sent yet"));
}

RobotPanel::RobotPanel(RobotPanelOptions options, QWidget* parent)
    : QWidget(parent), options_(std::move(options)) {
  std::string why;
  if (!options_.Check(&why)) throw std::invalid_argument("RobotPanelOptions: " + why);
  setObjectName("RobotPanel");

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  layout->setSpacing(6);

  auto* url_row = new QHBoxLayout();
  url_row->addWidget(new QLabel(tr("Robot:"), this));
  url_edit_ = new QLineEdit(this);
  url_edit_->setObjectName("RobotUrl");
  QString url = Q(options_.link.url);
  if (options_.use_settings) url = QSettings().value(kUrlKey, url).toString();
  url_edit_->setText(url);
  url_edit_->setToolTip(
      tr("The robot's rosbridge server, ws://HOST:PORT (`heed simon-sim` for Simon's stand-in)"));
  url_row->addWidget(url_edit_, 1);
  connect_button_ = new QPushButton(tr("Connect"), this);
  connect_button_->setToolTip(tr("Open the link to the robot"));
  url_row->addWidget(connect_button_);
  layout->addLayout(url_row);

  connection_ = new QLabel(tr("not connected"), this);
  connection_->setStyleSheet("color: #707070;");
  layout->addWidget(connection_);

  auto* actions = new QGridLayout();
  actions->setHorizontalSpacing(6);
  dry_run_button_ = new QPushButton(tr("Dry run"), this);
  dry_run_button_->setToolTip(
      tr("Ask the robot whether it can carry out the reviewed task, step by step, "
         "without moving anything"));
  actions->addWidget(dry_run_button_, 0, 0);
  approve_box_ = new QCheckBox(tr("I approve this task for the robot"), this);
  approve_box_->setToolTip(
      tr("Send is enabled only for a task you approved; any change to the review "
         "withdraws the approval"));
  actions->addWidget(approve_box_, 0, 1, 1, 2);
  send_button_ = new QPushButton(tr("Send"), this);
  send_button_->setToolTip(tr("Send the approved task to the robot and follow it step by step"));
  actions->addWidget(send_button_, 1, 0);
  cancel_button_ = new QPushButton(tr("Cancel"), this);
  cancel_button_->setToolTip(tr("Ask the robot to stop the running task after the current step"));
  actions->addWidget(cancel_button_, 1, 1);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setFormat(tr("no task sent"));
  actions->addWidget(progress_, 1, 2);
  actions->setColumnStretch(2, 1);
  layout->addLayout(actions);

  approval_ = new QLabel(this);
  approval_->setWordWrap(true);
  approval_->setStyleSheet("color: #707070;");
  approval_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  // Two lines whatever it says, for the same reason as the outcome line.
  approval_->setFixedHeight(2 * approval_->fontMetrics().lineSpacing() + 2);
  layout->addWidget(approval_);

  // The outcome line is always there, two lines high, so an outcome
  // appearing moves no button: a click aimed at Dry run after Connect lands
  // on Dry run.
  message_ = new QLabel(this);
  message_->setObjectName("RobotMessage");
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  message_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  message_->setMinimumHeight(2 * message_->fontMetrics().lineSpacing() + 2);
  message_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  message_->setFixedHeight(message_->minimumHeight());
  message_->setText(QString("<span style='color:%1'>%2</span>")
                        .arg(kQuietColour.name(), tr("No robot call yet: Connect, then Dry run.")));
  layout->addWidget(message_);

  list_title_ = new QLabel(tr("Steps"), this);
  layout->addWidget(list_title_);
  steps_ = new QListWidget(this);
  steps_->setObjectName("RobotSteps");
  steps_->setToolTip(tr("The dry run's verdict, or the progress of the send, step by step"));
  steps_->setMinimumHeight(60);

  desk_view_ = new DeskView(this);
  // The teacher shares the height between the steps and the desks; in a
  // short dock both stay visible at their minimum.
  auto* split = new QSplitter(Qt::Vertical, this);
  split->setChildrenCollapsible(false);
  split->addWidget(steps_);
  split->addWidget(desk_view_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  layout->addWidget(split, 1);

  connect(connect_button_, &QPushButton::clicked, this, &RobotPanel::ConnectToRobot);
  connect(dry_run_button_, &QPushButton::clicked, this, &RobotPanel::DryRun);
  connect(send_button_, &QPushButton::clicked, this, &RobotPanel::Send);
  connect(cancel_button_, &QPushButton::clicked, this, &RobotPanel::Cancel);
  connect(approve_box_, &QCheckBox::toggled, this, &RobotPanel::OnApproveToggled);
  connect(url_edit_, &QLineEdit::textEdited, this, [this] { connection_->setText(tr("not connected")); });
  ReviewChanged();
}

RobotPanel::~RobotPanel() {
  // A send still running cannot outlive the panel: ask the robot to stop.
  if (busy_ && link_) link_->Cancel();
}

void RobotPanel::SetDemonstratedDesk(const TaskDesk& desk) { desk_view_->SetDemonstrated(desk); }

QString RobotPanel::StatusHeading(LinkStatus status) {
  switch (status) {
    case LinkStatus::kOk:
      return tr("Done");
    case LinkStatus::kBadRequest:
      return tr("Not asked");
    case LinkStatus::kUnreachable:
      return tr("Robot unreachable");
    case LinkStatus::kConnectionLost:
      return tr("Connection lost");
    case LinkStatus::kRefused:
      return tr("Refused by the robot");
    case LinkStatus::kMalformedReply:
      return tr("Malformed reply");
    case LinkStatus::kTimeout:
      return tr("No answer in time");
    case LinkStatus::kCanceled:
      return tr("Canceled");
    case LinkStatus::kFailed:
      return tr("The robot failed");
    case LinkStatus::kBridgeFailure:
      return tr("Not run by the robot's bridge");
    case LinkStatus::kCancelNotConfirmed:
      return tr("Cancel not confirmed");
    case LinkStatus::kCancelTooLate:
      return tr("Cancel came too late");
  }
  return tr("Failed");
}

void RobotPanel::ReviewChanged() {
  // An approval is of the task as it was reviewed; once the review moves,
  // the teacher approves again (what would go out is no longer what was
  // read).
  const bool was = has_approved_;
  has_approved_ = false;
  approved_task_ = ApprovedTask{};
  {
    const QSignalBlocker block(approve_box_);
    approve_box_->setChecked(false);
  }
  approval_->setText(was ? tr("The review changed: approve the task again before sending it.")
                         : tr("Review the task, then approve it to send it."));
  UpdateButtons();
}

void RobotPanel::OnApproveToggled(bool on) {
  if (!on) {
    has_approved_ = false;
    approved_task_ = ApprovedTask{};
    approval_->setText(tr("Not approved: Send is disabled."));
    UpdateButtons();
    return;
  }
  ApprovedTask task;
  const Status st = provider_ ? provider_(&task) : Status::Error("there is no reviewed task yet");
  if (!st.ok()) {
    const QSignalBlocker block(approve_box_);
    approve_box_->setChecked(false);
    ShowOutcome(LinkStatus::kBadRequest, "the task cannot be approved: " + st.message());
    approval_->setText(tr("Not approved: the review must be complete first."));
    UpdateButtons();
    return;
  }
  // The task is taken now, when the teacher approves it, so a send carries
  // exactly what was approved.
  approved_task_ = task;
  has_approved_ = true;
  approval_->setText(
      tr("Approved: \"%1\", %n step(s), by %2 at %3.", nullptr, static_cast<int>(task.steps.size()))
          .arg(Q(task.name), Q(task.approved_by), Q(task.approved_at)));
  UpdateButtons();
}

RobotLink* RobotPanel::Link() {
  const std::string url = url_edit_->text().trimmed().toStdString();
  if (link_ && link_->options().url == url) return link_.get();
  RobotLinkOptions o = options_.link;
  o.url = url;
  std::string why;
  if (!o.Check(&why)) {
    ShowOutcome(LinkStatus::kBadRequest, "robot URL \"" + url + "\": " + why);
    return nullptr;
  }
  link_ = std::make_unique<RobotLink>(o);
  if (options_.use_settings) QSettings().setValue(kUrlKey, Q(url));
  return link_.get();
}

void RobotPanel::SetBusy(bool busy) {
  busy_ = busy;
  UpdateButtons();
}

void RobotPanel::UpdateButtons() {
  url_edit_->setEnabled(!busy_);
  connect_button_->setEnabled(!busy_);
  dry_run_button_->setEnabled(!busy_);
  approve_box_->setEnabled(!busy_);
  send_button_->setEnabled(!busy_ && has_approved_);
  send_button_->setToolTip(has_approved_
                               ? tr("Send the approved task to the robot and follow it step by step")
                               : tr("Approve the reviewed task first"));
  cancel_button_->setEnabled(busy_);
}

void RobotPanel::ShowOutcome(LinkStatus status, const std::string& given) {
  // The link names every failure; a call cut short from outside (the
  // application quitting under it) is the one that may not.
  const std::string message =
      given.empty() ? "the call ended before the robot answered (was the application asked to quit?)" : given;
  last_status_ = status;
  message_text_ = StatusHeading(status) + ": " + Q(message);
  const QColor colour = status == LinkStatus::kOk ? kOkColour : kFailColour;
  message_->setText(
      QString("<b style='color:%1'>%2:</b> %3")
          .arg(colour.name(), StatusHeading(status).toHtmlEscaped(), Q(message).toHtmlEscaped()));
  // The whole message in the tooltip: two lines may cut a long one.
  message_->setToolTip(message_text_);
  if (link_) {
    connection_->setText(link_->connected() ? tr("connected to %1").arg(Q(link_->options().url))
                                            : tr("not connected"));
  }
}

void RobotPanel::ListSteps(const ApprovedTask& task, const QString& state) {
  listed_ = task;
  steps_->clear();
  for (size_t i = 0; i < task.steps.size(); ++i) {
    auto* item = new QListWidgetItem(steps_);
    item->setData(Qt::UserRole, Q(task.steps[i].ToString()));
    item->setText(QString("%1. %2   %3").arg(i + 1).arg(Q(task.steps[i].ToString()), state));
    item->setForeground(kQuietColour);
  }
  progress_->setRange(0, std::max<int>(1, static_cast<int>(task.steps.size())));
  progress_->setValue(0);
  progress_->setFormat(tr("%v of %m steps"));
}

void RobotPanel::SetRow(int step, const QString& text, const QColor& colour) {
  if (step < 1) return;
  // A robot may report more steps than listed; the list grows to match.
  while (steps_->count() < step) {
    auto* item = new QListWidgetItem(steps_);
    item->setData(Qt::UserRole, QString("?"));
  }
  QListWidgetItem* item = steps_->item(step - 1);
  item->setText(QString("%1. %2   %3").arg(step).arg(item->data(Qt::UserRole).toString(), text));
  item->setForeground(colour);
  item->setToolTip(item->text());  // a long reason is cut at the list's edge
  steps_->scrollToItem(item);
}

void RobotPanel::ConnectToRobot() {
  if (busy_) return;
  RobotLink* link = Link();
  if (!link) return;
  SetBusy(true);
  connection_->setText(tr("connecting to %1 ...").arg(url_edit_->text().trimmed()));
  std::string message;
  const LinkStatus st = link->Connect(&message);
  SetBusy(false);
  ShowOutcome(st, st == LinkStatus::kOk ? "connected to " + link->options().url : message);
  emit Finished();
}

void RobotPanel::DryRun() {
  if (busy_) return;
  ApprovedTask task;
  const Status got = provider_ ? provider_(&task) : Status::Error("there is no reviewed task yet");
  if (!got.ok()) {
    ShowOutcome(LinkStatus::kBadRequest, "no task to check: " + got.message());
    return;
  }
  RobotLink* link = Link();
  if (!link) return;
  list_title_->setText(tr("Dry run of \"%1\"").arg(Q(task.name)));
  ListSteps(task, tr("checking ..."));
  SetBusy(true);
  const CheckResult r = link->Check(task);
  SetBusy(false);
  const int n = static_cast<int>(task.steps.size());
  for (int k = 1; k <= n; ++k) {
    if (r.ok() || (r.status == LinkStatus::kRefused && k < r.step)) {
      SetRow(k, tr("can do"), kOkColour);
    } else if (r.status == LinkStatus::kRefused && k == r.step) {
      SetRow(k, tr("cannot: %1").arg(Q(r.reason)), kFailColour);
    } else {
      SetRow(k,
             r.status == LinkStatus::kRefused ? tr("not checked (after the step it cannot do)")
                                              : tr("not checked"),
             kQuietColour);
    }
  }
  if (r.ok()) {
    progress_->setValue(n);
    ShowOutcome(LinkStatus::kOk, "dry run: the robot can carry out all " + std::to_string(n) + " step(s)");
  } else {
    ShowOutcome(r.status, r.message);
  }
  emit Finished();
}

void RobotPanel::Send() {
  if (busy_) return;
  if (!has_approved_) {
    ShowOutcome(LinkStatus::kBadRequest, "approve the reviewed task before sending it");
    return;
  }
  RobotLink* link = Link();
  if (!link) return;
  const ApprovedTask task = approved_task_;
  list_title_->setText(tr("Sending \"%1\"").arg(Q(task.name)));
  ListSteps(task, tr("waiting"));
  desk_view_->SetRobot(nullptr);
  SetBusy(true);
  const SendResult r = link->Send(task, [this](const StepProgress& p) {
    if (p.total > 0) progress_->setMaximum(p.total);
    if (p.state == "done") {
      SetRow(p.step, tr("done"), kOkColour);
      progress_->setValue(std::max(progress_->value(), p.step));
    } else {
      SetRow(p.step, Q(p.state) + " ...", kBusyColour);
    }
    emit StepProgressed(p.step, Q(p.state));
  });
  SetBusy(false);
  if (r.failed_step > 0) SetRow(r.failed_step, tr("refused"), kFailColour);
  if (r.status == LinkStatus::kCanceled || r.status == LinkStatus::kConnectionLost ||
      r.status == LinkStatus::kTimeout) {
    for (int k = r.steps_done + 1; k <= steps_->count(); ++k) {
      if (k != r.failed_step) SetRow(k, tr("not done"), kQuietColour);
    }
  }
  if (r.has_desk) desk_view_->SetRobot(&r.desk);
  list_title_->setText(tr("\"%1\" on the robot: %2").arg(Q(task.name), StatusHeading(r.status).toLower()));
  ShowOutcome(r.status, r.message);
  emit Finished();
}

void RobotPanel::Cancel() {
  if (busy_ && link_) {
    link_->Cancel();
    message_->setText(tr("Asking the robot to stop after the current step ..."));
  }
}

}  // namespace heed::ui
