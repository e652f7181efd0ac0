// roslibjs conformance test of `heed simon-sim` (issue 12): roslib's Action
// sends a task to /simon/execute_task, receives feedback per step and the
// result, calls /simon/check_task, and cancels a second goal mid-way.
//
// usage: node conformance.mjs HEED_BINARY
// Fails (exit 1) with a clear message when roslib is not installed: run
// `npm ci` in tests/robot/js (scripts/setup.sh does).
import { spawn } from 'node:child_process';

const heed = process.argv[2];
if (!heed) {
  console.error('usage: node conformance.mjs HEED_BINARY');
  process.exit(2);
}

// roslib 2.1 and its locked dependencies ask for node >= 20 but work on
// Debian 12's node 18.20.4, which this test runs under on a fresh machine.
const nodeMajor = Number(process.versions.node.split('.')[0]);
if (nodeMajor < 18) {
  console.error(`roslib conformance: FAILED: node ${process.versions.node} is older than 18, the oldest this test is known ` +
                'to work on (Debian 12\'s 18.20.4; roslib 2.1 asks for 20)');
  process.exit(1);
}

let ROSLIB;
try {
  ROSLIB = await import('roslib');
} catch (e) {
  console.error('roslib conformance: FAILED: the npm package roslib is not installed in tests/robot/js/node_modules ' +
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

// The first shared example's task on its own desk (heed-task/1).
const blocks = [[4, -0.3], [2, -0.09], [3, 0.08], [1, 0.15]].map(([id, x]) => ({ id, size: 0.06, position: [x, 0.05] }));
const steps = ['moveUp(1)', 'moveLeft(1)', 'moveDown(1)', 'placeRightOf(1,4)',
               'moveUp(4)', 'moveRight(4)', 'moveDown(4)', 'placeRightOf(4,1)'].map((text) => {
  const [, action, args] = text.match(/^(\w+)\((.*)\)$/);
  return { action, args: args.split(',').map(Number) };
});
const task = { format: 'heed-task/1', name: 'task1', desk: { blocks }, registered: [], steps };
const taskJson = JSON.stringify(task);

// With a goal thread per goal (rosbridge's send_action_goals_in_new_thread:=true),
// so the cancel below is read at once; bridge_faults.mjs covers the default.
const sim = spawn(heed, ['simon-sim', '--port', '0', '--step-time', '0.1', '--bridge-threads', 'new', '--quiet'], { stdio: ['ignore', 'pipe', 'inherit'] });
const guard = setTimeout(() => {
  console.error('roslib conformance: FAILED: no end within 60 s');
  sim.kill();
  process.exit(1);
}, 60000);

const url = await new Promise((resolve, reject) => {
  let out = '';
  sim.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/listening on (ws:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
  sim.on('exit', (code) => reject(new Error('heed simon-sim exited with ' + code + ' before listening')));
}).catch((e) => {
  console.error('roslib conformance: FAILED: ' + e.message);
  process.exit(1);
});

const ros = new ROSLIB.Ros({ url });
await new Promise((resolve, reject) => {
  ros.on('connection', resolve);
  ros.on('error', (e) => reject(new Error('roslib could not connect to ' + url + ': ' + e)));
});
check(true, 'roslib connected to ' + url);

const action = new ROSLIB.Action({ ros, name: '/simon/execute_task', actionType: 'heed_interfaces/action/ExecuteTask' });
const service = new ROSLIB.Service({ ros, name: '/simon/check_task', serviceType: 'heed_interfaces/srv/CheckTask' });

// The dry run.
const verdict = await new Promise((resolve) => service.callService({ task_json: taskJson }, resolve,
                                                                     (e) => resolve({ error: e })));
check(verdict.ok === true && verdict.step === 0, 'check_task says the task can be done: ' + JSON.stringify(verdict));

// A whole goal with feedback per step.
const feedback = [];
const result = await new Promise((resolve) => {
  action.sendGoal({ task_json: taskJson }, (r) => resolve({ r }), (f) => feedback.push(f), (e) => resolve({ e }));
});
check(result.r && result.r.success === true, 'the goal succeeded: ' + JSON.stringify(result.r ?? result.e).slice(0, 120));
check(feedback.length === 16, 'feedback per step: 16 messages (started and done for 8 steps), got ' + feedback.length);
check(feedback.length > 0 && feedback[0].step === 1 && feedback[0].total === 8 && feedback[0].action === 'moveUp(1)' &&
      feedback[0].state === 'started', 'first feedback is step 1/8 moveUp(1) started');
check(feedback.filter((f) => f.state === 'done').map((f) => f.step).join(',') === '1,2,3,4,5,6,7,8',
      'every step reported done in order');
let desk = null;
try {
  desk = JSON.parse(result.r?.desk_json ?? 'null');
} catch (e) {
  desk = null;
}
const b1 = desk?.blocks?.find((b) => b.id === 1);
const b4 = desk?.blocks?.find((b) => b.id === 4);
check(b1 && b4 && Math.abs(b4.position[0] - (b1.position[0] + 0.08)) < 1e-6,
      'the final desk has block 4 right of block 1 at the gap');

// A second goal canceled mid-way.
const feedback2 = [];
const canceled = await new Promise((resolve) => {
  const id = action.sendGoal({ task_json: taskJson }, (r) => resolve({ r }), (f) => {
    feedback2.push(f);
    if (f.step === 2 && f.state === 'done') action.cancelGoal(id);
  }, (e) => resolve({ e }));
});
check(typeof canceled.e === 'string' && canceled.e.includes('canceled'),
      'the canceled goal ends with roslib\'s canceled status: ' + String(canceled.e).slice(0, 100));
const done2 = feedback2.filter((f) => f.state === 'done').length;
check(done2 >= 2 && done2 < 8, 'the canceled goal stopped mid-way after ' + done2 + ' of 8 steps');

ros.close();
sim.kill();
clearTimeout(guard);
console.log(`roslib conformance: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
