# The verbs a user types. Every target installs what it needs into .venv first.
#   make run-sim [CONTROLLER=pid|tqc-hp|tqc-ea|tqc-hp-robust|tqc-ea-robust|tqc-ea-front] [VEHICLE=mola|bluerov2_heavy] [ISOLATE=1]
#   make run-mission MISSION=missions/survey.yaml [CONTROLLER=...] [ARGS=--lockstep]
#   make test [ISOLATE=1]
# Runs, evaluations and trainings write into the git-ignored runs/; `make ship-results`
# copies an evaluation's tables and figures into results/.
# ISOLATE=1 runs the target inside a private network namespace (root needed) with a
# multicast route on loopback, so LCM test traffic never reaches the machine's network.

PYTHON ?= python3
VENV ?= .venv
TORCH_SPEC ?= torch==2.13.0
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
CONTROLLER ?= pid
VEHICLE ?= mola
MISSION ?=
LOG ?=
ISOLATE ?= 0
ARGS ?=

ifeq ($(ISOLATE),1)
RUN = unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$$@"' sh
else
RUN =
endif

.PHONY: all venv run-sim run-mission test test-fast eval eval-goals eval-lcm front ship-results \
        tune-pid ship-gains train-hp train-ea ship-policy sweep ship-sweep fig2 mcap lcmtypes spy replay \
        bench bench-sim bench-power bench-controller bench-auth lint fit-power faults clean help

help:
	@echo "run:      run-sim run-mission MISSION=...   (CONTROLLER=... VEHICLE=... ARGS=...)"
	@echo "test:     test test-fast faults lint"
	@echo "evaluate: eval eval-goals eval-lcm front ship-results"
	@echo "lab:      tune-pid ship-gains train-hp train-ea ship-policy POLICY=hp [VEHICLE=...] sweep ship-sweep SWEEP=... fig2"
	@echo "tools:    spy replay LOG=... mcap LOG=... lcmtypes fit-power bench bench-*"
	@echo "ISOLATE=1 runs a target in a private network namespace (root)"

venv: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q "$(TORCH_SPEC)"
	$(PY) -m pip install -q -e ".[train,sweep,view,test,figures]"
	touch $(STAMP)

run-sim: $(STAMP)
	$(RUN) $(PY) -m auvstack.run_sim --controller $(CONTROLLER) --vehicle $(VEHICLE) $(ARGS)

run-mission: $(STAMP)
	@test -n "$(MISSION)" || (echo "make run-mission: give MISSION=path/to/mission.yaml" >&2; exit 2)
	$(RUN) $(PY) -m mission_runner.fly "$(MISSION)" --controller $(CONTROLLER) --vehicle $(VEHICLE) $(ARGS)

test: $(STAMP)
	$(RUN) $(PY) -m pytest -q $(ARGS)

# the in-process unit tests only: no LCM processes, no training
test-fast: $(STAMP)
	$(PY) -m pytest -q -m "not processes" $(ARGS)

lcmtypes: $(STAMP)
	$(PY) -m auvstack.lcmtypes_tool generate

spy: $(STAMP)
	$(PY) -m auvstack.lcmtypes_tool jar
	$(PY) -m auvstack.lcmtypes_tool spy

replay: $(STAMP)
	@test -n "$(LOG)" || (echo "make replay: give LOG=path/to/logfile" >&2; exit 2)
	$(RUN) $(PY) -m auvstack.replay "$(LOG)" $(ARGS)

bench: bench-sim bench-power bench-controller bench-auth

bench-sim: $(STAMP)
	$(RUN) $(PY) bench/bench_sim.py

# the shipped policies (models/), measured beside the PID as the README's table has them
BENCH_POLICIES ?= tqc-hp tqc-ea

bench-controller: $(STAMP)
	$(RUN) $(PY) bench/bench_controller.py pid $(BENCH_POLICIES)
	$(RUN) $(PY) bench/bench_controller.py pid tqc-hp --compensate-delay 0.045
	$(RUN) $(PY) bench/bench_controller.py pid --allocation min-power

bench-auth: $(STAMP)
	$(PY) bench/bench_auth.py

bench-power: $(STAMP)
	$(RUN) $(PY) bench/bench_power.py

lint: $(STAMP)
	$(PY) -m ruff check .

fit-power: $(STAMP)
	for v in 12 14 16 18 20; do $(PY) -m power_monitor fit --voltage $$v || exit 1; done

# The lab writes into runs/; shipping gains or a policy into the repository is its own verb.
tune-pid: $(STAMP)
	$(PY) -m learning.tune --vehicle $(VEHICLE) $(ARGS)

ship-gains: $(STAMP)
	$(PY) -m learning.tune --vehicle $(VEHICLE) --ship $(ARGS)

# VEHICLE=bluerov2_heavy takes learning/config/train_tqc_*_bluerov2_heavy.yaml
RECIPE_SUFFIX = $(if $(filter mola,$(VEHICLE)),,_$(VEHICLE))

train-hp: $(STAMP)
	$(PY) -m learning.train --config learning/config/train_tqc_hp$(RECIPE_SUFFIX).yaml $(ARGS)

train-ea: $(STAMP)
	$(PY) -m learning.train --config learning/config/train_tqc_ea$(RECIPE_SUFFIX).yaml $(ARGS)

# SWEEP=FILE: every trial of a sweep file on Ray (local, or RAY_ADDRESS=... for a cluster)
sweep: $(STAMP)
	@test -n "$(SWEEP)" || (echo "make sweep: give SWEEP=sweeps/FILE.yaml" >&2; exit 2)
	$(PY) -m learning.sweep "$(SWEEP)" $(ARGS)

# SWEEP=FILE: the table of its trials finished so far into results/sweeps/ (trains nothing)
ship-sweep: $(STAMP)
	@test -n "$(SWEEP)" || (echo "make ship-sweep: give SWEEP=sweeps/FILE.yaml" >&2; exit 2)
	$(PY) -m learning.sweep "$(SWEEP)" --finished-only --ship $(ARGS)

# POLICY=hp|ea|hp_robust|ea_robust|ea_front: copy the finished run of learning/config/train_tqc_<POLICY>.yaml
# (runs/<its name>, or ARGS=--out RUN_DIR) into controller_node/models/
ship-policy: $(STAMP)
	@test -n "$(POLICY)" || (echo "make ship-policy: give POLICY=hp, ea, hp_robust, ea_robust or ea_front" >&2; exit 2)
	$(PY) -m learning.train --config learning/config/train_tqc_$(POLICY)$(RECIPE_SUFFIX).yaml --ship $(ARGS)

# The paper's Fig. 2: SAC and TD3 on the from-scratch TQC-HP run's (v2) env, reward, seed
# and budget (~35 min each here), then the figure and table (results/fig2_algorithms.png, results/fig2.md).
fig2: $(STAMP)
	for a in sac td3; do test -f runs/fig2-$$a/policy.safetensors || $(PY) -m learning.train \
	    --config learning/config/fig2_$$a.yaml --out runs/fig2-$$a || exit 1; done
	$(PY) -m evaluation.fig2

eval: $(STAMP)
	$(PY) -m evaluation --vehicle $(VEHICLE) $(ARGS)

# LOG=FILE.lcmlog [OUT=FILE.mcap]: a recorded log as MCAP for Foxglove
mcap: $(STAMP)
	@test -n "$(LOG)" || (echo "make mcap: give LOG=path/to/file.lcmlog" >&2; exit 2)
	$(PY) -m foxglove_bridge.export "$(LOG)" $(OUT) $(ARGS)

# the PID family's power-accuracy front, the policies on it (runs/eval/front.md, .png)
front: $(STAMP)
	$(PY) -m evaluation.front $(ARGS)

eval-goals: $(STAMP)
	$(PY) -m evaluation.goals --vehicle $(VEHICLE) $(ARGS)

# The shipped results (results/) change only here: the newest `make eval` / `make eval-goals`
# / `make eval-lcm` output in runs/eval/ is copied over them.
ship-results: $(STAMP)
	$(PY) -m evaluation.ship_results --vehicle $(VEHICLE) $(ARGS)

eval-lcm: $(STAMP)
	$(RUN) $(PY) -m evaluation.lcm_eval $(ARGS)

faults: $(STAMP)
	$(RUN) $(PY) -m pytest -q -s tests/test_faults.py $(ARGS)

clean:
	rm -rf build .pytest_cache
