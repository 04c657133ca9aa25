// Python bindings of the policy runner (weights files, scripted controllers, evaluation, the
// C++ rollout loop) and of the batched replica environment VecEnv (vec_env.h).
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "bindings.h"
#include "formbench/lib/instance.h"
#include "formbench/policy/episode.h"
#include "formbench/policy/policy_file.h"
#include "formbench/policy/scripted.h"
#include "vec_env.h"

namespace formbench::python {
namespace {

using policy::Controller;

// A controller (weights file or scripted:NAME) with the episode bookkeeping act() needs.
struct PyPolicy {
  std::string spec;
  bool stochastic = false;
  std::unique_ptr<Controller> controller;
  int reset_envs = -1, reset_n = -1;
  const policy::LoadedPolicy* loaded() const {
    const auto* a = dynamic_cast<const policy::ActorController*>(controller.get());
    return a ? &a->policy() : nullptr;
  }
};

PyPolicy make_policy(const std::string& spec, bool stochastic) {
  PyPolicy p;
  p.spec = spec;
  p.stochastic = stochastic;
  const bool named = spec.rfind("scripted:", 0) == 0;
  p.controller = policy::make_controller(named                           ? spec
                                         : spec.rfind("policy:", 0) == 0 ? spec.substr(7)
                                                                         : spec,
                                         stochastic);
  return p;
}

void reset_policy(PyPolicy& p, const std::vector<std::uint64_t>& seeds, int n) {
  require(n >= 1, "n must be at least 1");
  p.controller->reset(seeds, n);
  p.reset_envs = static_cast<int>(seeds.size());
  p.reset_n = n;
}

policy::PhysicsSettings physics_of(const py::object& physics, const PyPolicy* pol) {
  if (!physics.is_none()) {
    nlohmann::json j = to_json(physics);
    return policy::physics_from_json(j, "physics");
  }
  if (pol && pol->loaded()) return pol->loaded()->meta.physics;
  return policy::PhysicsSettings{};
}

policy::RewardSettings rewards_of(const py::object& rewards) {
  policy::RewardSettings r;
  if (rewards.is_none()) return r;
  const nlohmann::json j = to_json(rewards);
  require(j.is_object(), "rewards: expected a dict");
  for (auto it = j.begin(); it != j.end(); ++it) {
    require(it.value().is_number(), "rewards: " + it.key() + " must be a number");
    const double v = it.value().get<double>();
    require(std::isfinite(v), "rewards: " + it.key() + " must be finite");
    if (it.key() == "r_in")
      r.r_in = v;
    else if (it.key() == "alpha_p")
      r.alpha_p = v;
    else if (it.key() == "r_collide")
      r.r_collide = v;
    else if (it.key() == "r_success")
      r.r_success = v;
    else
      throw InputError("rewards: unknown key '" + it.key() +
                       "' (known: r_in, alpha_p, r_collide, r_success)");
  }
  return r;
}

py::dict episode_dict(const policy::EpisodeResult& e, bool trajectory) {
  py::dict d;
  d["seed"] = e.seed;
  d["success"] = e.success;
  d["success_step"] = e.success_step;
  d["steps"] = e.steps;
  d["return"] = e.mean_return;
  d["collision_steps"] = e.collision_steps;
  d["final_positions"] = points_array(e.final_positions);
  d["final_headings"] = doubles_array(e.final_headings);
  d["final_s_load"] = e.final_loads.s_load;
  d["final_strict_success"] = e.final_loads.strict_success;
  d["trajectory_hash"] = fmt::format("{:016x}", e.trajectory_hash);
  if (trajectory) {
    py::list steps;
    for (const auto& s : e.trajectory) steps.append(points_array(s));
    d["trajectory"] = steps;
  }
  return d;
}

// Checks of act()'s input and output (the messages of `formbench act`); the message is built only
// on failure, since these loops run over every value of every step.
void check_obs(const float* d, size_t total, size_t dim) {
  for (size_t k = 0; k < total; ++k)
    if (!std::isfinite(d[k]))
      throw InputError("obs: row " + std::to_string(k / dim) + " holds a non-finite value");
}

void check_actions(const float* a, size_t rows) {
  for (size_t r = 0; r < rows; ++r)
    if (!std::isfinite(a[2 * r]) || !std::isfinite(a[2 * r + 1]))
      throw InputError("obs: row " + std::to_string(r) +
                       " drives the actor to a non-finite output (observation values too large)");
}

// `formbench act` (bench/src/cmd_policy.cc): rows evaluated independently by the actor.
py::array_t<float> act_rows(
    const policy::LoadedPolicy& p, bool stochastic,
    const py::array_t<float, py::array::c_style | py::array::forcecast>& obs, std::uint64_t seed) {
  const int rows = static_cast<int>(obs.shape(0)), dim = static_cast<int>(obs.shape(1));
  require(rows >= 1, "obs: no rows (one row per agent is expected)");
  require(dim == p.actor.input_dim(), "obs: rows must hold " + std::to_string(p.actor.input_dim()) +
                                          " numbers (the policy's observation dimension)");
  py::array_t<float> actions({static_cast<py::ssize_t>(rows), py::ssize_t{2}});
  const float* d = obs.data();
  float* a = actions.mutable_data();
  py::gil_scoped_release release;
  check_obs(d, static_cast<size_t>(rows) * dim, static_cast<size_t>(dim));
  if (stochastic) {
    std::vector<Rng> rngs;
    for (int r = 0; r < rows; ++r) rngs.push_back(Rng::stream(seed, static_cast<std::uint64_t>(r)));
    std::vector<Rng*> ptr;
    for (Rng& r : rngs) ptr.push_back(&r);
    p.actor.sample(d, rows, p.meta.u_range, ptr, a);
  } else {
    p.actor.act(d, rows, p.meta.u_range, a);
  }
  check_actions(a, static_cast<size_t>(rows));
  return actions;
}

// A NumPy view of a VecEnv buffer; the capsule keeps the buffers alive.
template <typename T>
py::array view(const std::shared_ptr<VecEnvBuffers>& b, std::vector<T>& v,
               std::vector<py::ssize_t> shape, py::dtype dtype) {
  auto* keep = new std::shared_ptr<VecEnvBuffers>(b);
  py::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<VecEnvBuffers>*>(p); });
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t s = sizeof(T);
  for (size_t k = shape.size(); k-- > 0;) {
    strides[k] = s;
    s *= shape[k];
  }
  py::array a(dtype, shape, strides, v.data(), base);
  a.attr("flags").attr("writeable") = false;
  return a;
}

struct PyVecEnv {
  std::unique_ptr<VecEnv> env;
  py::object obs, rewards, terminated, truncated;
  py::dict info;
  py::dict physics_json;
};

std::unique_ptr<PyVecEnv> make_vec_env(const std::string& env, int n, int num_envs,
                                       std::uint64_t seed, int max_steps, bool stop_at_success,
                                       bool auto_reset, const py::object& physics,
                                       const py::object& rewards, const py::object& layout) {
  VecEnvConfig c;
  c.env = parse_env(env);
  c.n = n;
  c.num_envs = num_envs;
  c.seed = seed;
  c.settings.max_steps = max_steps;
  c.settings.stop_at_success = stop_at_success;
  c.auto_reset = auto_reset;
  const PyPolicy* pol = nullptr;
  if (!layout.is_none() && py::isinstance<PyPolicy>(layout)) pol = &layout.cast<const PyPolicy&>();
  c.settings.physics = physics_of(physics, pol);
  c.settings.rewards = rewards_of(rewards);
  if (pol)
    c.layout = pol->controller->layout();
  else if (!layout.is_none())
    c.layout = policy::ObservationLayout::from_json(to_json(layout), "layout");
  auto out = std::make_unique<PyVecEnv>();
  {
    py::gil_scoped_release release;
    out->env = std::make_unique<VecEnv>(c);
  }
  const std::shared_ptr<VecEnvBuffers>& b = out->env->buffers();
  const py::ssize_t E = b->envs, N = b->n, D = b->obs_dim;
  const py::dtype f32 = py::dtype::of<float>(), f64 = py::dtype::of<double>(),
                  bl = py::dtype::of<bool>(), i32 = py::dtype::of<std::int32_t>(),
                  u64 = py::dtype::of<std::uint64_t>();
  out->obs = view(b, b->obs, {E, N, D}, f32);
  out->rewards = view(b, b->rewards, {E, N}, f32);
  out->terminated = view(b, b->terminated, {E}, bl);
  out->truncated = view(b, b->truncated, {E}, bl);
  py::dict& info = out->info;
  info["success"] = view(b, b->success, {E}, bl);
  info["loads"] = view(b, b->loads, {E, N}, f64);
  info["s_load"] = view(b, b->s_load, {E}, f64);
  info["inside"] = view(b, b->inside, {E, N}, bl);
  info["colliding"] = view(b, b->colliding, {E, N}, bl);
  info["positions"] = view(b, b->positions, {E, N, 2}, f64);
  info["velocities"] = view(b, b->velocities, {E, N, 2}, f64);
  info["headings"] = view(b, b->headings, {E, N}, f64);
  info["steps"] = view(b, b->steps, {E}, i32);
  info["episode_seed"] = view(b, b->episode_seed, {E}, u64);
  info["episode_return"] = view(b, b->episode_return, {E}, f64);
  info["success_step"] = view(b, b->success_step, {E}, i32);
  info["final_return"] = view(b, b->final_return, {E}, f64);
  info["final_steps"] = view(b, b->final_steps, {E}, i32);
  info["final_success_step"] = view(b, b->final_success_step, {E}, i32);
  info["final_seed"] = view(b, b->final_seed, {E}, u64);
  info["final_positions"] = view(b, b->final_positions, {E, N, 2}, f64);
  out->physics_json = from_json(policy::physics_to_json(c.settings.physics));
  return out;
}

}  // namespace

namespace {

// Physics defaults, observation layouts and the scripted controllers' names.
void bind_policy_functions(py::module_& m) {
  m.def(
      "physics_defaults",
      []() { return from_json(policy::physics_to_json(policy::PhysicsSettings{})); },
      "VMAS's physics constants as formbench uses them (SPEC §5); pass a dict with any subset "
      "of these keys as physics=.");
  m.def(
      "observation_layout_paper",
      []() { return from_json(policy::ObservationLayout::paper().to_json()); },
      "The paper's observation layout (3N + 27 values) as a dict.");
  m.def("scripted_controllers", &policy::scripted_controller_names,
        "Names accepted after 'scripted:' by Policy (e.g. load-feedback).");
}

// The Policy class (weights files and scripted controllers).
void bind_policy_class(py::module_& m) {
  py::class_<PyPolicy>(m, "Policy", R"doc(
A controller: an imported MAPPO actor (a formbench weights file, see tools/export_policy.py) or
a scripted controller ('scripted:load-feedback'). act() maps a batch of observations to
actions.)doc")
      .def(py::init(&make_policy), py::arg("spec"), py::arg("stochastic") = false,
           "spec: a weights file path (or 'policy:PATH') or 'scripted:NAME'.")
      .def_property_readonly("name", [](const PyPolicy& p) { return p.controller->name(); })
      .def_property_readonly(
          "team_size", [](const PyPolicy& p) { return p.controller->team_size(); },
          "N the actor was trained for, 0 when any N works.")
      .def_property_readonly(
          "layout", [](const PyPolicy& p) { return from_json(p.controller->layout().to_json()); })
      .def(
          "obs_dim", [](const PyPolicy& p, int n) { return p.controller->layout().dimension(n); },
          py::arg("n"))
      .def_property_readonly(
          "physics",
          [](const PyPolicy& p) -> py::object {
            return p.loaded() ? from_json(policy::physics_to_json(p.loaded()->meta.physics))
                              : py::object(py::none());
          },
          "The physics recorded in the weights file (None for scripted controllers).")
      .def_property_readonly("metadata",
                             [](const PyPolicy& p) -> py::object {
                               const policy::LoadedPolicy* l = p.loaded();
                               if (!l) return py::none();
                               py::dict d;
                               d["n_agents"] = l->meta.n_agents;
                               d["activation"] = policy::activation_name(l->meta.activation);
                               d["u_range"] = l->meta.u_range;
                               d["hidden_sizes"] = l->meta.hidden_sizes;
                               return d;
                             })
      .def(
          "reset",
          [](PyPolicy& p, const std::vector<std::uint64_t>& seeds, int n) {
            reset_policy(p, seeds, n);
          },
          py::arg("seeds"), py::arg("n"),
          "Starts one episode per seed (clears scripted memory; seeds stochastic sampling).")
      .def(
          "act",
          [](PyPolicy& p, const py::array_t<float, py::array::c_style | py::array::forcecast>& obs,
             int step, std::uint64_t seed) {
            require(obs.ndim() == 3 || obs.ndim() == 2,
                    "obs: expected an array [envs, agents, obs_dim] or [agents, obs_dim]");
            const int rows2 = static_cast<int>(obs.shape(0));
            const bool flat = obs.ndim() == 2;
            if (flat && p.loaded()) return act_rows(*p.loaded(), p.stochastic, obs, seed);
            // [agents, obs_dim] for a scripted controller: one team.
            const int n = flat ? rows2 : static_cast<int>(obs.shape(1));
            const int envs = flat ? 1 : static_cast<int>(obs.shape(0));
            const int dim = static_cast<int>(obs.shape(obs.ndim() - 1));
            require(envs >= 1 && n >= 1, "obs: empty batch");
            const int want = p.controller->layout().dimension(n);
            require(dim == want, "obs: rows must hold " + std::to_string(want) +
                                     " numbers (the observation dimension for N = " +
                                     std::to_string(n) + "), not " + std::to_string(dim));
            const float* d = obs.data();
            const size_t total = static_cast<size_t>(envs) * static_cast<size_t>(n) * dim;
            std::vector<py::ssize_t> shape(obs.shape(), obs.shape() + obs.ndim());
            shape.back() = 2;
            py::array_t<float> actions(shape);
            float* a = actions.mutable_data();
            {
              py::gil_scoped_release release;
              check_obs(d, total, static_cast<size_t>(dim));
              if (p.reset_envs != envs || p.reset_n != n) {
                std::vector<std::uint64_t> seeds;
                for (int e = 0; e < envs; ++e) seeds.push_back(static_cast<std::uint64_t>(e));
                reset_policy(p, seeds, n);
              }
              std::vector<int> slots(static_cast<size_t>(envs));
              for (int e = 0; e < envs; ++e) slots[static_cast<size_t>(e)] = e;
              p.controller->act(d, slots, n, step, a);
              check_actions(a, static_cast<size_t>(envs) * static_cast<size_t>(n));
            }
            return actions;
          },
          py::arg("obs"), py::arg("step") = 0, py::arg("seed") = 0, R"doc(
Actions (v, omega) for observations [envs, agents, obs_dim], float32 of shape [envs, agents, 2].
A 2-D [rows, obs_dim] batch is `formbench act`: for an actor, independent rows (stochastic rows
drawn from Rng::stream(seed, row) as `act --stochastic --seed`); for a scripted controller, one
team. Deterministic actors give u_range * tanh(loc). A batch of another shape than
the last reset() resets the policy with seeds 0..envs-1. Releases the GIL.)doc");
}

// evaluate and rollouts: episodes on the replica.
void bind_evaluation(py::module_& m) {
  m.def(
      "evaluate",
      [](const py::object& pol, const std::string& env, int n, int runs, int max_steps,
         std::uint64_t seed, int jobs, bool stochastic, bool stop_at_success,
         const py::object& physics) {
        PyPolicy owned;
        const PyPolicy* p = nullptr;
        if (py::isinstance<PyPolicy>(pol)) {
          p = &pol.cast<const PyPolicy&>();
        } else {
          owned = make_policy(pol.cast<std::string>(), stochastic);
          p = &owned;
        }
        const Env e = parse_env(env);
        require(e != Env::kTable4, "--env must be one of E1..E5");
        require(max_steps >= 1, "--max-steps must be at least 1");
        policy::EpisodeSettings s;
        s.max_steps = max_steps;
        s.stop_at_success = stop_at_success;
        s.physics = physics_of(physics, p);
        policy::EvaluationResult r;
        {
          py::gil_scoped_release release;
          r = policy::evaluate(e, n, runs, seed, *p->controller, s, jobs);
        }
        py::dict d;
        d["controller"] = p->controller->name();
        d["env"] = env_name(r.env);
        d["n"] = r.n;
        d["runs"] = r.runs;
        d["seed"] = r.seed;
        d["max_steps"] = s.max_steps;
        d["sr"] = r.sr;
        // MES is undefined when no run succeeded: None, as `eval --format json` prints null.
        d["mes"] = std::isnan(r.mes) ? py::object(py::none()) : py::object(py::float_(r.mes));
        d["mean_return"] = r.mean_return;
        d["collisions_per_episode"] = r.collisions_per_episode;
        d["wall_s"] = r.wall_s;
        d["physics"] = from_json(policy::physics_to_json(s.physics));
        d["observation_layout"] = from_json(p->controller->layout().to_json());
        py::list eps;
        for (const policy::EpisodeResult& ep : r.episodes) eps.append(episode_dict(ep, false));
        d["episodes"] = eps;
        return d;
      },
      py::arg("policy"), py::arg("env"), py::arg("n"), py::arg("runs") = 150,
      py::arg("max_steps") = 400, py::arg("seed") = 0, py::arg("jobs") = 1,
      py::arg("stochastic") = false, py::arg("stop_at_success") = true,
      py::arg("physics") = py::none(), R"doc(
`formbench eval`: runs episodes on scenes generate_scene(env, n, seed + k), k < runs, and returns
the same dict as `formbench eval --format json` (sr, mes, mean_return, episodes, ...). policy is a
Policy or a spec string. Physics defaults to the weights file's. Releases the GIL.)doc");

  m.def(
      "run_episodes",
      [](const std::vector<Scene>& scenes, PyPolicy& p, int max_steps, bool stop_at_success,
         const py::object& physics, bool record_trajectory) {
        policy::EpisodeSettings s;
        s.max_steps = max_steps;
        s.stop_at_success = stop_at_success;
        s.record_trajectory = record_trajectory;
        s.physics = physics_of(physics, &p);
        std::vector<policy::EpisodeResult> res;
        {
          py::gil_scoped_release release;
          res = policy::run_episodes(scenes, *p.controller, s);
          p.reset_envs = -1;  // run_episodes reset the controller with the scenes' seeds
        }
        py::list l;
        for (const policy::EpisodeResult& e : res) l.append(episode_dict(e, record_trajectory));
        return l;
      },
      py::arg("scenes"), py::arg("policy"), py::arg("max_steps") = 400,
      py::arg("stop_at_success") = true, py::arg("physics") = py::none(),
      py::arg("record_trajectory") = false, R"doc(
The C++ rollout loop (policy::run_episodes, the loop of `formbench eval`): all scenes stepped
together, one controller call per step. Returns one dict per scene (seed, success, success_step,
steps, return, collision_steps, final_positions, final_headings, trajectory_hash[, trajectory]).
Releases the GIL.)doc");
}

// The VecEnv class: E1-E5 as one batched environment.
void bind_vec_env(py::module_& m) {
  py::class_<PyVecEnv>(m, "VecEnv", R"doc(
The replica environments E1-E5 (SPEC §5) as one batched environment: num_envs worlds of n
agents stepped together in C++. Arrays are NumPy views of the environment's own buffers
(read-only, no copies), shaped [envs, agents, ...], and are overwritten in place by the next
reset()/step(): copy what you keep. Environment e's first episode is the scene of
generate_scene(env, n, seed + e), the scene of `formbench eval --seed SEED` run e.)doc")
      .def(py::init(&make_vec_env), py::arg("env") = "E3", py::arg("n") = 5,
           py::arg("num_envs") = 150, py::arg("seed") = 0, py::arg("max_steps") = 400,
           py::arg("stop_at_success") = true, py::arg("auto_reset") = true,
           py::arg("physics") = py::none(), py::arg("rewards") = py::none(),
           py::arg("layout") = py::none(), R"doc(
physics: dict of physics settings (see physics_defaults()); rewards: dict with r_in, alpha_p,
r_collide, r_success; layout: an observation layout dict or a Policy (its layout and, unless
physics is given, its physics). stop_at_success ends an episode at its first successful step
(terminated); max_steps truncates it. auto_reset restarts a finished environment at once with
the next unused seed; without it a finished environment is frozen until reset().)doc")
      .def(
          "reset",
          [](PyVecEnv& v, const py::object& seed) {
            {
              py::gil_scoped_release release;
              if (seed.is_none())
                v.env->reset();
              else
                v.env->reset(seed.cast<std::uint64_t>());
            }
            return v.obs;
          },
          py::arg("seed") = py::none(),
          "Restarts every environment (env e: scene seed seed + e) and returns the observations.")
      .def(
          "step",
          [](PyVecEnv& v,
             const py::array_t<float, py::array::c_style | py::array::forcecast>& actions) {
            const VecEnvConfig& c = v.env->config();
            require(actions.ndim() == 3 && actions.shape(0) == c.num_envs &&
                        actions.shape(1) == c.n && actions.shape(2) == 2,
                    "actions: expected shape (" + std::to_string(c.num_envs) + ", " +
                        std::to_string(c.n) + ", 2)");
            const float* a = actions.data();
            {
              py::gil_scoped_release release;
              v.env->step(a);
            }
            return py::make_tuple(v.obs, v.rewards, v.terminated, v.truncated, v.info);
          },
          py::arg("actions"), R"doc(
Steps every running environment with actions [envs, agents, 2] (v, omega; float32 is used
without a copy). Returns (obs, rewards, terminated, truncated, info): obs [envs, agents,
obs_dim] float32, per-agent rewards [envs, agents] float32, terminated/truncated [envs] bool,
info a dict of views: success, loads, s_load, inside, colliding, positions, velocities, headings,
steps, episode_seed, episode_return, success_step and final_* of each environment's last
finished episode. After an auto-reset, obs and the state arrays show the new episode, while
rewards, terminated, truncated and success describe the step that ended the old one.)doc")
      .def_property_readonly("obs", [](const PyVecEnv& v) { return v.obs; })
      .def_property_readonly("rewards", [](const PyVecEnv& v) { return v.rewards; })
      .def_property_readonly("terminated", [](const PyVecEnv& v) { return v.terminated; })
      .def_property_readonly("truncated", [](const PyVecEnv& v) { return v.truncated; })
      .def_property_readonly("info", [](const PyVecEnv& v) { return v.info; })
      .def_property_readonly("num_envs", [](const PyVecEnv& v) { return v.env->config().num_envs; })
      .def_property_readonly("n", [](const PyVecEnv& v) { return v.env->config().n; })
      .def_property_readonly("env", [](const PyVecEnv& v) { return env_name(v.env->config().env); })
      .def_property_readonly("obs_dim", [](const PyVecEnv& v) { return v.env->buffers()->obs_dim; })
      .def_property_readonly("max_steps",
                             [](const PyVecEnv& v) { return v.env->config().settings.max_steps; })
      .def_property_readonly("physics", [](const PyVecEnv& v) { return v.physics_json; })
      .def_property_readonly(
          "layout", [](const PyVecEnv& v) { return from_json(v.env->config().layout.to_json()); })
      .def(
          "scene", [](const PyVecEnv& v, int e) { return v.env->scene(e); }, py::arg("e"),
          "A copy of environment e's current scene.")
      .def(
          "frozen", [](const PyVecEnv& v, int e) { return v.env->frozen(e); }, py::arg("e"),
          "True when environment e finished and waits for reset() (auto_reset=False).");
}

}  // namespace

void bind_policy(py::module_& m) {
  bind_policy_functions(m);
  bind_policy_class(m);
  bind_evaluation(m);
  bind_vec_env(m);
}

}  // namespace formbench::python
