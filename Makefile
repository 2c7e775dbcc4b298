# The verbs a user types; `make` or `make help` lists them, one line each (the `##` comments).
# Every target installs what it needs into .venv first. Runs, evaluations and trainings write
# into the git-ignored runs/; shipping into the repository (results/, controller_node/models/)
# is its own verb. ISOLATE=1 runs a target's LCM processes inside a private network namespace
# (root) with a multicast route on loopback, so test traffic never reaches the machine's network.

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
POLICY ?=
SEED ?=
RUN ?=

ifeq ($(ISOLATE),1)
IN_NETNS = unshare -n sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$$@"' sh
else
IN_NETNS =
endif

.PHONY: help venv run-sim run-hil run-mission plan test test-fast faults lint eval eval-goals eval-lcm \
        front ship-results tune-pid ship-gains train ship-policy card cards sweep ship-sweep fig2 ship-fig2 mcap \
        lcmtypes spy replay bench bench-sim bench-power bench-controller bench-auth fit-power clean

help: ## list the targets, one line each
	@grep -E '^[a-z0-9-]+:.*## ' $(MAKEFILE_LIST) | sed -E 's/^([a-z0-9-]+):.*## (.*)/  \1|\2/' \
	    | awk -F'|' '{printf "%-18s %s\n", $$1, $$2}'
	@echo "Variables: CONTROLLER= VEHICLE= MISSION= POLICY= SEED= RUN= SWEEP= LOG= ARGS= ISOLATE=1"

venv: $(STAMP) ## create .venv with the pinned dependencies

# pip's own output goes to .venv/install.log and is shown only if the install fails: the
# editable install's build backend prints a notice on every install that is not news.
$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@echo "installing the pinned dependencies into $(VENV) (log: $(VENV)/install.log)"
	@( $(PY) -m pip install -q --upgrade pip && \
	   $(PY) -m pip install -q "$(TORCH_SPEC)" && \
	   $(PY) -m pip install -q -e ".[train,sweep,view,test,figures,vehicle]" ) \
	    > $(VENV)/install.log 2>&1 || (cat $(VENV)/install.log >&2; exit 1)
	@touch $(STAMP)

run-sim: $(STAMP) ## fly the Fig. 3 start on sim + controller + power monitor (CONTROLLER= VEHICLE=)
	$(IN_NETNS) $(PY) -m auvstack.run_sim --controller $(CONTROLLER) --vehicle $(VEHICLE) $(ARGS)

run-hil: $(STAMP) ## fly the Fig. 3 start through the BlueROV2 Heavy's drivers against sim_node --devices (CONTROLLER=)
	$(IN_NETNS) $(PY) -m auvstack.run_sim --launch hil_bluerov2_heavy.yaml --controller $(CONTROLLER) $(ARGS)

run-mission: $(STAMP) ## fly a waypoint mission over LCM (MISSION=FILE CONTROLLER= VEHICLE=)
	@test -n "$(MISSION)" || (echo "make run-mission: give MISSION=path/to/mission.yaml" >&2; exit 2)
	$(IN_NETNS) $(PY) -m mission_runner.fly "$(MISSION)" --controller $(CONTROLLER) --vehicle $(VEHICLE) $(ARGS)

# CONTROLLER= on the command line plans that one; left out, every shipped controller at once
plan: $(STAMP) ## a mission's time, energy and battery per controller, in-process (MISSION=FILE [CONTROLLER=] [VEHICLE=])
	@test -n "$(MISSION)" || (echo "make plan: give MISSION=path/to/mission.yaml" >&2; exit 2)
	$(PY) -m evaluation.plan "$(MISSION)" $(if $(filter file,$(origin CONTROLLER)),,--controller $(CONTROLLER)) --vehicle $(VEHICLE) $(ARGS)

# Worker processes for the suite (pytest-xdist): more than the cores, as many tests wait on
# real processes, sockets and the wall clock rather than compute (5 took longer than 4).
# The tests run side by side, so each process keeps to one thread of numba, OpenMP and
# torch: threads of their own would only contend for the same two cores. An idle worker
# takes tests queued for a busy one (--dist worksteal), so none runs on alone at the end.
TEST_JOBS ?= 4
ONE_THREAD = OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 NUMBA_NUM_THREADS=1

# The tests marked realtime measure wall-clock timing: they run after the rest, alone, so
# that the other tests' load cannot add to the latency they measure (pytest exits 5 when
# ARGS selects none of them).
test: $(STAMP) ## the whole test suite, TEST_JOBS at a time (ISOLATE=1 in a private network namespace)
	$(ONE_THREAD) $(IN_NETNS) $(PY) -m pytest -q -n $(TEST_JOBS) --dist worksteal -m "not realtime" $(ARGS)
	$(ONE_THREAD) $(IN_NETNS) $(PY) -m pytest -q -m realtime $(ARGS) || [ $$? -eq 5 ]

test-fast: $(STAMP) ## the in-process unit tests only: no LCM processes, no training
	$(ONE_THREAD) $(PY) -m pytest -q -n 2 -m "not processes" $(ARGS)

lcmtypes: $(STAMP) ## regenerate the Python LCM types from lcmtypes/*.lcm
	$(PY) -m auvstack.lcmtypes_tool generate

spy: $(STAMP) ## build the types jar and start lcm-spy (needs a display)
	$(PY) -m auvstack.lcmtypes_tool jar
	$(PY) -m auvstack.lcmtypes_tool spy

replay: $(STAMP) ## play a recorded log back onto the bus (LOG=FILE)
	@test -n "$(LOG)" || (echo "make replay: give LOG=path/to/logfile" >&2; exit 2)
	$(IN_NETNS) $(PY) -m auvstack.replay "$(LOG)" $(ARGS)

bench: bench-sim bench-power bench-controller bench-auth ## every benchmark; they print their figures

bench-sim: $(STAMP) ## the batched core's throughput, one vehicle's speed, lockstep over LCM
	$(IN_NETNS) $(PY) bench/bench_sim.py

# the shipped policies (models/), measured beside the PID as the README's table has them
BENCH_POLICIES ?= tqc-hp tqc-ea

bench-controller: $(STAMP) ## controller_node's sensors-in to PWM-out latency, p50 / p99
	$(IN_NETNS) $(PY) bench/bench_controller.py pid $(BENCH_POLICIES)
	$(IN_NETNS) $(PY) bench/bench_controller.py pid tqc-hp --compensate-delay 0.045
	$(IN_NETNS) $(PY) bench/bench_controller.py pid --allocation min-power

bench-auth: $(STAMP) ## what signing and verifying a command costs
	$(PY) bench/bench_auth.py

bench-power: $(STAMP) ## power_monitor keeping up with 1 kHz of 8-thruster PWM
	$(IN_NETNS) $(PY) bench/bench_power.py

lint: $(STAMP) ## ruff over the tree
	$(PY) -m ruff check .

fit-power: $(STAMP) ## refit the T200 PWM-to-watts polynomials from the measured data
	for v in 12 14 16 18 20; do $(PY) -m power_monitor fit --voltage $$v || exit 1; done

# The lab writes into runs/; shipping gains or a policy into the repository is its own verb.
tune-pid: $(STAMP) ## tune the PID's 36 gains into runs/ (VEHICLE=)
	$(PY) -m learning.tune --vehicle $(VEHICLE) $(ARGS)

ship-gains: $(STAMP) ## tune and ship the gains into controller_node/config/ (VEHICLE=)
	$(PY) -m learning.tune --vehicle $(VEHICLE) --ship $(ARGS)

# POLICY=tqc-hp [VEHICLE=bluerov2_heavy] -> learning/recipes/tqc_hp[_bluerov2_heavy].yaml
RECIPE = learning/recipes/$(subst -,_,$(POLICY))$(if $(filter mola,$(VEHICLE)),,_$(VEHICLE)).yaml
SEED_SET = $(if $(SEED),--set seed=$(SEED))
# the run folder: RUN=DIR, else runs/<policy>[-<vehicle>][-seed<N>]
RUN_DIR = $(if $(RUN),$(RUN),runs/$(POLICY)$(if $(filter mola,$(VEHICLE)),,-$(VEHICLE))$(if $(SEED),-seed$(SEED)))

train: $(STAMP) ## train a shipped policy from its recipe into runs/ (POLICY= [SEED=] [VEHICLE=])
	@test -n "$(POLICY)" || (echo "make train: give POLICY=tqc-hp, tqc-ea, tqc-hp-robust, tqc-ea-front or tqc-ea-robust" >&2; exit 2)
	@test -f "$(RECIPE)" || (echo "make train: no recipe $(RECIPE) (POLICY=$(POLICY) VEHICLE=$(VEHICLE))" >&2; exit 2)
	$(PY) -m learning.train --config $(RECIPE) $(SEED_SET) --out $(RUN_DIR) $(ARGS)

# the robustness protocol's output to take a card from (make eval ARGS=--robustness writes it)
ROBUSTNESS ?=
CARD_FROM = $(foreach f,$(ROBUSTNESS),--robustness $(f))

ship-policy: $(STAMP) ## copy a finished run into controller_node/models/ with its robustness card (POLICY= RUN=DIR [VEHICLE=] [ROBUSTNESS=FILE.json])
	@test -n "$(POLICY)" || (echo "make ship-policy: give POLICY=tqc-hp, tqc-ea, tqc-hp-robust, tqc-ea-front or tqc-ea-robust" >&2; exit 2)
	@test -f "$(RECIPE)" || (echo "make ship-policy: no recipe $(RECIPE) (POLICY=$(POLICY) VEHICLE=$(VEHICLE))" >&2; exit 2)
	$(PY) -m learning.train --config $(RECIPE) $(SEED_SET) --out $(RUN_DIR) --ship $(ARGS)
	$(PY) -m evaluation.card $(POLICY) --vehicle $(VEHICLE) $(CARD_FROM)

card: $(STAMP) ## (re)write a shipped policy's robustness card: the protocol, or ROBUSTNESS=FILE.json (POLICY= [VEHICLE=])
	@test -n "$(POLICY)" || (echo "make card: give POLICY=tqc-hp, tqc-ea, tqc-hp-robust, tqc-ea-front or tqc-ea-robust" >&2; exit 2)
	$(PY) -m evaluation.card $(POLICY) --vehicle $(VEHICLE) $(CARD_FROM)

cards: $(STAMP) ## regenerate the README's and docs/vehicle.md's tables from the policies' cards
	$(PY) -m evaluation.card --tables

sweep: $(STAMP) ## train and evaluate a sweep file's trials on Ray (SWEEP=FILE; local unless RAY_ADDRESS)
	@test -n "$(SWEEP)" || (echo "make sweep: give SWEEP=sweeps/FILE.yaml" >&2; exit 2)
	$(PY) -m learning.sweep "$(SWEEP)" $(ARGS)

ship-sweep: $(STAMP) ## table a sweep's finished trials into results/sweeps/ (SWEEP=FILE; trains nothing)
	@test -n "$(SWEEP)" || (echo "make ship-sweep: give SWEEP=sweeps/FILE.yaml" >&2; exit 2)
	$(PY) -m learning.sweep "$(SWEEP)" --finished-only --ship $(ARGS)

# SAC and TD3 on Fig. 2's TQC recipe (~35 min each on 2 cores), then the figure and table
fig2: $(STAMP) ## the paper's Fig. 2: SAC and TD3 against TQC, trained into runs/ (runs/eval/fig2/)
	for a in sac td3; do test -f runs/fig2-$$a/policy.safetensors || $(PY) -m learning.train \
	    --config learning/recipes/fig2_$$a.yaml --out runs/fig2-$$a || exit 1; done
	$(PY) -m evaluation.fig2

ship-fig2: $(STAMP) ## copy the Fig. 2 runs and the figure into results/ (after make fig2)
	$(PY) -m evaluation.fig2 --ship

eval: $(STAMP) ## Table II on the 729-episode grid, in-process (ARGS=--robustness adds the robustness table)
	$(PY) -m evaluation --vehicle $(VEHICLE) $(ARGS)

mcap: $(STAMP) ## a recorded log as MCAP for Foxglove (LOG=FILE.lcmlog [OUT=FILE.mcap])
	@test -n "$(LOG)" || (echo "make mcap: give LOG=path/to/file.lcmlog" >&2; exit 2)
	$(PY) -m foxglove_bridge.export "$(LOG)" $(OUT) $(ARGS)

front: $(STAMP) ## the PID family's power-accuracy front with the policies on it (runs/eval/)
	$(PY) -m evaluation.front $(ARGS)

eval-goals: $(STAMP) ## the goal protocol: 1458 start-goal pairs at any heading
	$(PY) -m evaluation.goals --vehicle $(VEHICLE) $(ARGS)

# The shipped results (results/) change only here: the newest `make eval` / `make eval-goals`
# / `make eval-lcm` output in runs/eval/ is copied over them.
ship-results: $(STAMP) ## copy the newest evaluation in runs/eval/ into results/
	$(PY) -m evaluation.ship_results --vehicle $(VEHICLE) $(ARGS)

eval-lcm: $(STAMP) ## a sample of the grid through the real LCM processes, against in-process
	$(IN_NETNS) $(PY) -m evaluation.lcm_eval $(ARGS)

faults: $(STAMP) ## the fault tests alone, printing what each node said
	$(IN_NETNS) $(PY) -m pytest -q -s tests/test_faults.py $(ARGS)

clean: ## remove build leftovers
	rm -rf build .pytest_cache
