// The plant's compiled loop talks to pybullet's physics server through its C API
// (PhysicsClientC_API.h) instead of its Python API: three calls per physics step.
//
// pybullet keeps the C handle of a Python client to itself; its plugin API hands every plugin a
// client of the same in-process server (b3PluginContext::m_physClient). This file is such a
// plugin: `executePluginCommand` on a client registers that client's handle in a slot and
// answers the slot number, and the functions below work on a slot. Built by `make` against the
// headers of the pinned pybullet's source distribution (tools/build_bullet_bridge.py).
#include "PhysicsClientC_API.h"
#include "SharedMemoryPublic.h"
#include "plugins/b3PluginAPI.h"
#include "plugins/b3PluginContext.h"

namespace {
const int SLOTS = 1024;
b3PhysicsClientHandle clients[SLOTS];

b3PhysicsClientHandle client(int slot) {
    return (slot >= 0 && slot < SLOTS) ? clients[slot] : 0;
}
}  // namespace

extern "C" {

B3_SHARED_API int initPlugin_xt28(struct b3PluginContext*) { return SHARED_MEMORY_MAGIC_NUMBER; }

B3_SHARED_API void exitPlugin_xt28(struct b3PluginContext* context) {
    for (int i = 0; i < SLOTS; i++)
        if (clients[i] == context->m_physClient) clients[i] = 0;
}

// The slot of the calling client's server (registering it on first call); -1 if all are taken.
B3_SHARED_API int executePluginCommand_xt28(struct b3PluginContext* context,
                                            const struct b3PluginArguments*) {
    for (int i = 0; i < SLOTS; i++)
        if (clients[i] == context->m_physClient) return i;
    for (int i = 0; i < SLOTS; i++)
        if (!clients[i]) {
            clients[i] = context->m_physClient;
            return i;
        }
    return -1;
}

// The base's position, quaternion, velocity and angular velocity (13 values, as
// getBasePositionAndOrientation and getBaseVelocity give them) and n joints' positions and
// velocities at their q and u indices (getJointInfo's qIndex, uIndex). 0, or -1 on failure.
B3_SHARED_API int xt28_read(int slot, int body, int n, const int* q_index, const int* u_index,
                            double* base, double* q, double* qd) {
    b3PhysicsClientHandle c = client(slot);
    if (!c) return -1;
    b3SharedMemoryStatusHandle status =
        b3SubmitClientCommandAndWaitStatus(c, b3RequestActualStateCommandInit(c, body));
    if (!status || b3GetStatusType(status) != CMD_ACTUAL_STATE_UPDATE_COMPLETED) return -1;
    const double* actual_q = 0;
    const double* actual_qd = 0;
    b3GetStatusActualState(status, 0, 0, 0, 0, &actual_q, &actual_qd, 0);
    for (int k = 0; k < 7; k++) base[k] = actual_q[k];
    for (int k = 0; k < 6; k++) base[7 + k] = actual_qd[k];
    for (int i = 0; i < n; i++) {
        q[i] = actual_q[q_index[i]];
        qd[i] = actual_qd[u_index[i]];
    }
    return 0;
}

// n joint torques at their u indices (setJointMotorControlArray, TORQUE_CONTROL), then a force at
// a point and a torque on the base, world frame (applyExternalForce, applyExternalTorque). The
// force and the torque go in a command each, as pybullet's Python API sends them: a command's
// second entry is misplaced (b3ApplyExternalForce writes entry k's vector at k, the server reads
// it at 3 k).
B3_SHARED_API int xt28_write(int slot, int body, int n, const int* u_index, const double* torques,
                             const double* force, const double* at, const double* torque) {
    b3PhysicsClientHandle c = client(slot);
    if (!c) return -1;
    b3SharedMemoryCommandHandle command = b3JointControlCommandInit2(c, body, CONTROL_MODE_TORQUE);
    for (int i = 0; i < n; i++) b3JointControlSetDesiredForceTorque(command, u_index[i], torques[i]);
    if (!b3SubmitClientCommandAndWaitStatus(c, command)) return -1;
    command = b3ApplyExternalForceCommandInit(c);
    b3ApplyExternalForce(command, body, -1, force, at, EF_WORLD_FRAME);
    if (!b3SubmitClientCommandAndWaitStatus(c, command)) return -1;
    command = b3ApplyExternalForceCommandInit(c);
    b3ApplyExternalTorque(command, body, -1, torque, EF_WORLD_FRAME);
    return b3SubmitClientCommandAndWaitStatus(c, command) ? 0 : -1;
}

// One stepSimulation. 0, or -1 on failure.
B3_SHARED_API int xt28_step(int slot) {
    b3PhysicsClientHandle c = client(slot);
    if (!c) return -1;
    b3SharedMemoryStatusHandle status =
        b3SubmitClientCommandAndWaitStatus(c, b3InitStepSimulationCommand(c));
    return (status && b3GetStatusType(status) == CMD_STEP_FORWARD_SIMULATION_COMPLETED) ? 0 : -1;
}
}
