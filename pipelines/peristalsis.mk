# Example 1 of Acharya et al. end to end: gastric peristalsis in the closed stomach.
#   make -C pipelines peristalsis [PRESET=demo|standard|paper|smoke] [MARGIN_CELLS=N] [READING=literal]
#                                 [GEOMETRY=default|empty|meal|patient_like]
# Chain (each a file target on its inputs, so editing one parameter file re-runs only the
# stages after it):
#   1. geometry  stomach-geom: the stomach alone (dome closed, open only at the duodenal end
#                beyond the pylorus), data/stomach.json + data/peristalsis/$(PRESET).geometry.json
#   2. fibers    fiber-assign: CM circular, LM longitudinal fibers, activation planes
#   3. case      data/peristalsis/$(PRESET).case.json with the run's paths filled in, resolved
#                by `gisim check` (grid sized around the structure, materials and Table 2
#                inlined): case.json is kept beside the outputs and reproduces the run
#   4. run       gisim run; an interrupted run resumes from its last checkpoint as long as
#                case.json has not changed since
#   5. report    summary.md/json (the paper's observations, the cost), plots and the six
#                Figure 7 stages as PNGs (gnuplot, no display needed)
#   6. render    3D pictures and movies (gisim render, offscreen on a private Xvfb): the wall
#                coloured by lambda whole and cut open on the mid-plane, the mid-plane speed with
#                the wall's section (data/views/peristalsis.json), stills at four times, every
#                frame into an MP4 and a GIF per view, a ParaView state (.pvsm) per view
# Presets: smoke (8 mm mesh, h = 7 mm; the test suite), demo (6 mm mesh, h = 5 mm; the default
# pipeline), standard (3 mm mesh, h = 2.5 mm), paper (2 mm mesh, h = 1.5 mm: our choice, the
# paper does not state its grid spacing).
# Variants share their preset's geometry and fibers (the same mesh, so only the named parameter
# differs) and run in results/peristalsis/<preset>[_margin<N>][_literal]:
#   MARGIN_CELLS=N   the fluid box's margin around the stomach, N cells (the presets use 3 or 4)
#   READING=literal  the paper's activation formula as printed (sigma = 1 at all times) instead
#                    of the window reading its prose describes (data/activation_table2*.json)
# Another stomach of the geometry library (pipelines/geometries.mk) runs in
# results/peristalsis/<preset>_<geometry>[...] with its own geometry and fibers:
#   GEOMETRY=empty|meal|patient_like   a 0.25 L or 1.5 L fill state, or the imported surface
PRESET ?= demo
PERISTALSIS_PRESETS := demo standard paper smoke
ifeq ($(filter $(PRESET),$(PERISTALSIS_PRESETS)),)
$(error PRESET=$(PRESET): allowed presets are $(PERISTALSIS_PRESETS))
endif
MARGIN_CELLS ?=
READING      ?= window
ifeq ($(filter $(READING),window literal),)
$(error READING=$(READING): allowed readings are window literal)
endif
ifneq ($(MARGIN_CELLS),)
ifeq ($(shell echo '$(MARGIN_CELLS)' | grep -Ex '[1-9][0-9]?'),)
$(error MARGIN_CELLS=$(MARGIN_CELLS): allowed is a whole number of cells from 1 to 99)
endif
endif
GEOMETRY ?= default
ifeq ($(filter $(GEOMETRY),$(GEOMETRY_NAMES)),)
$(error GEOMETRY=$(GEOMETRY): allowed geometries are $(GEOMETRY_NAMES))
endif
PERI_STOMACH  := $(PRESET)$(if $(filter-out default,$(GEOMETRY)),_$(GEOMETRY))
PERI_VARIANT  := $(PERI_STOMACH)$(if $(MARGIN_CELLS),_margin$(MARGIN_CELLS))$(if $(filter literal,$(READING)),_literal)
PERI_GEOM     := $(RESULTS)/peristalsis/$(PERI_STOMACH)
PERI_DIR      := $(RESULTS)/peristalsis/$(PERI_VARIANT)
PERI_PRESET   := $(DATA)/peristalsis/$(PRESET)
PERI_SIM      := $(PERI_DIR)/run
PERI_PICTURES := $(PERI_DIR)/pictures
PERI_SCHEDULE := $(DATA)/activation_table2$(if $(filter literal,$(READING)),_literal).json
# The preset's case with the variant's changes: the margin in metres (cells times the preset's
# spacing) and the schedule file.
PERI_CASE_EDITS := -e 's|@RUN@|$(PERI_GEOM)|g' -e 's|@DATA@|$(DATA)|g' \
  -e 's|$(DATA)/activation_table2.json|$(PERI_SCHEDULE)|'
ifneq ($(MARGIN_CELLS),)
PERI_SPACING := $(shell sed -nE 's/.*"spacing": *([0-9.eE+-]+).*/\1/p' $(PERI_PRESET).case.json)
PERI_CASE_EDITS += -e 's|"margin": *[0-9.eE+-]*|"margin": $(shell awk 'BEGIN { printf "%.6g", $(MARGIN_CELLS) * $(PERI_SPACING) }')|'
endif

# One meshing thread: Gmsh's parallel surface meshing gives a slightly different mesh on every
# run (17.76 k to 17.80 k tets at the smoke preset), one thread the same mesh, so a run repeats.
$(PERI_GEOM)/geometry/stomach.msh: $(DATA)/stomach.json $(PERI_PRESET).geometry.json $(GEOMETRY_INPUTS_$(GEOMETRY)) \
                                   $(BIN)/stomach-geom
	$(BIN)/stomach-geom --params $(DATA)/stomach.json $(GEOMETRY_ARGS_$(GEOMETRY)) --set-file $(PERI_PRESET).geometry.json \
	  --model stomach --threads 1 --out $(PERI_GEOM)/geometry --quiet

$(PERI_GEOM)/fibers/stomach_fibers.vtu: $(PERI_GEOM)/geometry/stomach.msh $(BIN)/fiber-assign $(DATA)/fibers.json $(DATA)/lm_guide_curves.json
	$(BIN)/fiber-assign --mesh $< --planes $(PERI_GEOM)/geometry/planes.json --params $(DATA)/fibers.json \
	  --guide-curves $(DATA)/lm_guide_curves.json --out $(PERI_GEOM)/fibers --quiet

# gisim is order-only here: rebuilding the solver does not throw away a finished run.
$(PERI_DIR)/case.json: $(PERI_PRESET).case.json $(PERI_GEOM)/fibers/stomach_fibers.vtu $(DATA)/materials.json \
                       $(PERI_SCHEDULE) | $(BIN)/gisim
	mkdir -p $(PERI_DIR)
	sed $(PERI_CASE_EDITS) $(PERI_PRESET).case.json > $(PERI_DIR)/case.input.json
	$(BIN)/gisim check $(PERI_DIR)/case.input.json > $@.tmp && mv $@.tmp $@ && rm $(PERI_DIR)/case.input.json

# run_summary.json appears only when the run finished, so an interrupted run re-enters here
# and resumes from the checkpoint set's manifest (written last, so its presence means a whole
# set; gisim refuses a torn one); a checkpoint older than case.json belongs to other
# parameters and is dropped.
$(PERI_SIM)/run_summary.json: $(PERI_DIR)/case.json
	@if [ -f $(PERI_SIM)/checkpoint.json ] && [ $(PERI_SIM)/checkpoint.json -nt $< ]; then \
	  echo "peristalsis: resuming from $(PERI_SIM)/checkpoint.json"; \
	  $(TIMEIT) $(BIN)/gisim run $< --out $(PERI_SIM) --restart $(PERI_SIM)/checkpoint.json; \
	else \
	  rm -rf $(PERI_SIM); $(TIMEIT) $(BIN)/gisim run $< --out $(PERI_SIM); \
	fi

$(PERI_DIR)/summary.md: $(PERI_SIM)/run_summary.json
	$(BIN)/gisim report $(PERI_SIM) --out $(PERI_DIR)

# The time series, the six Figure 7 stages (mid-plane) and the wall coloured by lambda at
# three times (3D); each PNG's name is printed. gisim is order-only, as for the case.
$(PERI_PICTURES)/stage_1_pylorus_closed.png: $(PERI_SIM)/run_summary.json $(REPO)/pipelines/peristalsis_frames.sh \
                                             $(REPO)/pipelines/peristalsis_frame.gp $(REPO)/pipelines/peristalsis_plots.gp \
                                             $(REPO)/pipelines/peristalsis_wall.sh $(REPO)/pipelines/peristalsis_wall.gp \
                                             | $(BIN)/gisim
	mkdir -p $(PERI_PICTURES)
	gnuplot -e "dir='$(PERI_SIM)'; out='$(PERI_PICTURES)/peristalsis'" $(REPO)/pipelines/peristalsis_plots.gp
	@for p in volume sections jet; do echo "$(PERI_PICTURES)/peristalsis_$$p.png"; done
	sh $(REPO)/pipelines/peristalsis_frames.sh $(PERI_SIM) $(PERI_PICTURES)
	sh $(REPO)/pipelines/peristalsis_wall.sh $(BIN)/gisim $(PERI_SIM) $(PERI_PICTURES) 1.5 2.25 3.0

PERI_VIEWS  := $(DATA)/views/peristalsis.json
PERI_RENDER := $(PERI_PICTURES)/3d
$(PERI_RENDER)/render.json: $(PERI_SIM)/run_summary.json $(PERI_VIEWS) | $(BIN)/gisim
	$(TIMEIT) $(BIN)/gisim render $(PERI_SIM) --views $(PERI_VIEWS) --out $(PERI_RENDER) --times 0.5,1.5,2.25,3.0 \
	  --movie --quiet

.PHONY: peristalsis
peristalsis: $(PERI_DIR)/summary.md $(PERI_PICTURES)/stage_1_pylorus_closed.png $(PERI_RENDER)/render.json
	@echo "peristalsis ($(PERI_VARIANT)): open $(PERI_SIM)/run.pvd in ParaView (or $(PERI_RENDER)/wall.pvsm as a state);" \
	  "summary $(PERI_DIR)/summary.md; pictures $(PERI_PICTURES)/, 3D pictures and movies $(PERI_RENDER)/"

PIPELINE_TARGETS += peristalsis

# The activation schedule in both readings of the paper's Gaussian law (Table 2), lambda(t) per
# plane sampled by `gisim schedule` (the solver's own law): make -C pipelines activation-plot
ACTIVATION_OUT := $(RESULTS)/activation
$(ACTIVATION_OUT)/lambda_window_vs_literal.png: $(DATA)/activation_table2.json $(DATA)/activation_table2_literal.json \
                                                $(REPO)/pipelines/activation_plot.gp $(BIN)/gisim
	mkdir -p $(ACTIVATION_OUT)
	$(BIN)/gisim schedule $(DATA)/activation_table2.json --from 0 --to 4 --step 0.005 > $(ACTIVATION_OUT)/lambda_window.csv.tmp
	mv $(ACTIVATION_OUT)/lambda_window.csv.tmp $(ACTIVATION_OUT)/lambda_window.csv
	$(BIN)/gisim schedule $(DATA)/activation_table2_literal.json --from 0 --to 4 --step 0.005 > $(ACTIVATION_OUT)/lambda_literal.csv.tmp
	mv $(ACTIVATION_OUT)/lambda_literal.csv.tmp $(ACTIVATION_OUT)/lambda_literal.csv
	gnuplot -e "window='$(ACTIVATION_OUT)/lambda_window.csv'; literal='$(ACTIVATION_OUT)/lambda_literal.csv'; png='$@.tmp'" \
	  $(REPO)/pipelines/activation_plot.gp
	mv $@.tmp $@
	@echo "$@"

.PHONY: activation-plot
activation-plot: $(ACTIVATION_OUT)/lambda_window_vs_literal.png

# Grid convergence and box margin of Example 1: smoke (h = 7 mm), demo (5 mm) and standard
# (2.5 mm) side by side, with the observed order and a Richardson estimate of each observation,
# and the demo at 3 (its own), 6 and 10 cells of margin. Each run is the pipeline above (runs
# already finished are kept); the table, json and plot go to results/peristalsis/convergence/.
# The standard run takes about 75 min on 2 cores, the whole study about 2 h.
PERI_CONVERGENCE := $(RESULTS)/peristalsis/convergence
.PHONY: peristalsis-convergence
peristalsis-convergence:
	@for v in "PRESET=smoke" "PRESET=demo" "PRESET=standard" "PRESET=demo MARGIN_CELLS=6" "PRESET=demo MARGIN_CELLS=10"; do \
	  $(MAKE) --no-print-directory -f $(REPO)/pipelines/Makefile peristalsis $$v || exit 1; \
	done
	mkdir -p $(PERI_CONVERGENCE)
	$(BIN)/gisim convergence --grid smoke=$(RESULTS)/peristalsis/smoke/run --grid demo=$(RESULTS)/peristalsis/demo/run \
	  --grid standard=$(RESULTS)/peristalsis/standard/run --margin "3 cells"=$(RESULTS)/peristalsis/demo/run \
	  --margin "6 cells"=$(RESULTS)/peristalsis/demo_margin6/run --margin "10 cells"=$(RESULTS)/peristalsis/demo_margin10/run \
	  --out $(PERI_CONVERGENCE)
	gnuplot -e "dat='$(PERI_CONVERGENCE)/convergence.dat'; png='$(PERI_CONVERGENCE)/convergence.png'" \
	  $(REPO)/pipelines/peristalsis_convergence.gp
	@echo "peristalsis-convergence: $(PERI_CONVERGENCE)/convergence.md, convergence.png"
