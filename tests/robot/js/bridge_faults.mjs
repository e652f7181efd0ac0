// roslibjs against `heed simon-sim` answering as rosbridge 2.x does (issue
// 24): a refused step, a busy Simon, an unknown action and a cancel in
// rosbridge's default threading, each as roslib 2.1 reports it. The reason
// must reach roslib's failed callback as text (not "[object Object]").
//
// usage: node bridge_faults.mjs HEED_BINARY
// Fails (exit 1) with a clear message when roslib is not installed: run
// `npm ci` in tests/robot/js (scripts/setup.sh does).
import { spawn } from 'node:child_process';

const heed = process.argv[2];
if (!heed) {
  console.error('usage: node bridge_faults.mjs HEED_BINARY');
  process.exit(2);
}
// roslib 2.1 and its locked dependencies ask for node >= 20 but work on
// Debian 12's node 18.20.4, which this test runs under on a fresh machine.
const nodeMajor = Number(process.versions.node.split('.')[0]);
if (nodeMajor < 18) {
  console.error(`roslib bridge faults: FAILED: node ${process.versions.node} is older than 18, the oldest this test is ` +
                'known to work on (Debian 12\'s 18.20.4; roslib 2.1 asks for 20)');
  process.exit(1);
}
let ROSLIB;
try {
  ROSLIB = await import('roslib');
} catch (e) {
  console.error('roslib bridge faults: FAILED: the npm package roslib is not installed in tests/robot/js/node_modules ' +
                '(run `npm ci` in tests/robot/js, as scripts/setup.sh does): ' + e.message);
  process.exit(1);
}

let passed = 0;
let failed = 0;
function check(condition, what) {
  if (condition) {
    passed++;
    console.log('ok   ' + what);
  } else {
    failed++;
    console.log('FAIL ' + what);
  }
}

const blocks = [[4, -0.3], [2, -0.09], [3, 0.08], [1, 0.15]].map(([id, x]) => ({ id, size: 0.06, position: [x, 0.05] }));
const toSteps = (texts) => texts.map((text) => {
  const [, action, args] = text.match(/^(\w+)\((.*)\)$/);
  return { action, args: args.split(',').map(Number) };
});
const task1 = ['moveUp(1)', 'moveLeft(1)', 'moveDown(1)', 'placeRightOf(1,4)',
               'moveUp(4)', 'moveRight(4)', 'moveDown(4)', 'placeRightOf(4,1)'];
const taskJson = (texts) => JSON.stringify({ format: 'heed-task/1', name: 'task1', desk: { blocks }, registered: [],
                                             steps: toSteps(texts) });

const sims = [];
async function startSim(args) {
  const sim = spawn(heed, ['simon-sim', '--port', '0', '--quiet', ...args], { stdio: ['ignore', 'pipe', 'inherit'] });
  sims.push(sim);
  return new Promise((resolve, reject) => {
    let out = '';
    sim.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on (ws:\/\/\S+)/);
      if (m) resolve(m[1]);
    });
    sim.on('exit', (code) => reject(new Error('heed simon-sim exited with ' + code + ' before listening')));
  });
}
async function connect(url) {
  const ros = new ROSLIB.Ros({ url });
  await new Promise((resolve, reject) => {
    ros.on('connection', resolve);
    ros.on('error', (e) => reject(new Error('roslib could not connect to ' + url + ': ' + e)));
  });
  return ros;
}
function sendGoal(action, json, onFeedback = () => {}) {
  let id;
  const done = new Promise((resolve) => {
    id = action.sendGoal({ task_json: json }, (r) => resolve({ r }), (f) => onFeedback(f, id), (e) => resolve({ e }));
  });
  return { id, done };
}

const guard = setTimeout(() => {
  console.error('roslib bridge faults: FAILED: no end within 90 s');
  for (const s of sims) s.kill();
  process.exit(1);
}, 90000);

try {
  // simon-sim as rosbridge is by default.
  const url = await startSim(['--step-time', '0.1']);
  const ros = await connect(url);
  const action = new ROSLIB.Action({ ros, name: '/simon/execute_task', actionType: 'heed_interfaces/action/ExecuteTask' });

  // A step Simon refuses: block 3 is not held at step 3.
  const refusedSteps = [...task1];
  refusedSteps[2] = 'moveDown(3)';
  const refused = await sendGoal(action, taskJson(refusedSteps)).done;
  check(typeof refused.e === 'string' && refused.e.includes('Action was aborted: ') &&
        refused.e.includes('block 3 is not held (the hand holds block 1)') && !refused.e.includes('[object Object]'),
        'a refused step reaches the failed callback with its reason as text: ' + String(refused.e).slice(0, 140));

  // An unknown action: the bridge finds no action server.
  const nope = new ROSLIB.Action({ ros, name: '/simon/nope', actionType: 'heed_interfaces/action/ExecuteTask' });
  const unknown = await sendGoal(nope, taskJson(task1)).done;
  check(typeof unknown.e === 'string' && unknown.e.includes('No action server available'),
        'an unknown action fails with the bridge\'s reason as text: ' + String(unknown.e));

  // Busy: a second client's goal while the first runs is rejected.
  const ros2 = await connect(url);
  const action2 = new ROSLIB.Action({ ros: ros2, name: '/simon/execute_task',
                                      actionType: 'heed_interfaces/action/ExecuteTask' });
  let busy = null;
  const first = sendGoal(action, taskJson(task1), (f) => {
    if (f.step === 1 && f.state === 'done' && busy === null) busy = sendGoal(action2, taskJson(task1)).done;
  });
  const firstResult = await first.done;
  const busyResult = busy ? await busy : { e: 'no second goal sent' };
  check(firstResult.r && firstResult.r.success === true, 'the first goal succeeds');
  check(typeof busyResult.e === 'string' && busyResult.e.includes('Action goal was rejected'),
        'a second goal while Simon is busy fails with the reason as text: ' + String(busyResult.e));

  // Cancel in rosbridge's default threading: read only after the goal ends,
  // so the goal runs to its end and succeeds.
  const feedback = [];
  const late = sendGoal(action, taskJson(task1), (f, id) => {
    feedback.push(f);
    if (f.step === 2 && f.state === 'done') action.cancelGoal(id);
  });
  const lateResult = await late.done;
  check(lateResult.r && lateResult.r.success === true &&
        feedback.filter((f) => f.state === 'done').length === 8,
        'a cancel in the default threading comes too late: all 8 steps done, result ' +
        JSON.stringify(lateResult.r ?? lateResult.e).slice(0, 80));
  ros.close();
  ros2.close();

  // With a goal thread (send_action_goals_in_new_thread:=true) it stops mid-way.
  const urlNew = await startSim(['--step-time', '0.1', '--bridge-threads', 'new']);
  const rosNew = await connect(urlNew);
  const actionNew = new ROSLIB.Action({ ros: rosNew, name: '/simon/execute_task',
                                        actionType: 'heed_interfaces/action/ExecuteTask' });
  const fbNew = [];
  const canceled = await sendGoal(actionNew, taskJson(task1), (f, id) => {
    fbNew.push(f);
    if (f.step === 2 && f.state === 'done') actionNew.cancelGoal(id);
  }).done;
  check(typeof canceled.e === 'string' && canceled.e.includes('Action was canceled: ') &&
        canceled.e.includes('canceled after'),
        'with a goal thread the cancel stops the goal: ' + String(canceled.e).slice(0, 100));
  rosNew.close();
} catch (e) {
  check(false, 'unexpected error: ' + e.message);
}

for (const s of sims) s.kill();
clearTimeout(guard);
console.log(`roslib bridge faults: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
