# The geometry library (data/geometries/): every ready stomach built with its fibers and its
# section picture, and its build's time and peak memory printed.
#   make -C pipelines geometries
#   $(RESULTS)/geometries/<name>/geometry/   stomach-geom's outputs (stomach.msh, planes.json, report.json, ...)
#   $(RESULTS)/geometries/<name>/fibers/     fiber-assign's (stomach_fibers.vtu and its report)
#   $(RESULTS)/geometries/<name>/stomach_midplane.png
# Names: default (data/stomach.json, Table 1's 0.85 L), empty (a 0.25 L fill state), meal (a
# 1.5 L fill state), patient_like (grown from a synthetic segmented cavity surface,
# data/geometries/patient_like_cavity.ply). GEOMETRY_MESH_SIZE sets the mesh size [m].
GEOMETRY_NAMES     := default empty meal patient_like
GEOMETRY_LIB       := $(RESULTS)/geometries
GEOMETRY_MESH_SIZE ?= 0.004
GEOMETRY_ARGS_default      :=
GEOMETRY_ARGS_empty        := --set-file $(DATA)/geometries/empty.json
GEOMETRY_ARGS_meal         := --set-file $(DATA)/geometries/meal.json
GEOMETRY_ARGS_patient_like := --cavity-surface $(DATA)/geometries/patient_like_cavity.ply
GEOMETRY_INPUTS_empty        := $(DATA)/geometries/empty.json
GEOMETRY_INPUTS_meal         := $(DATA)/geometries/meal.json
GEOMETRY_INPUTS_patient_like := $(DATA)/geometries/patient_like_cavity.ply

# The meshes are kept: fiber-assign and Example 1 read them.
.PRECIOUS: $(GEOMETRY_LIB)/%/geometry/stomach.msh
.SECONDEXPANSION:
$(GEOMETRY_LIB)/%/geometry/stomach.msh: $(DATA)/stomach.json $$(GEOMETRY_INPUTS_$$*) $(BIN)/stomach-geom
	@echo "geometries: $* (mesh size $(GEOMETRY_MESH_SIZE) m)"
	@mkdir -p $(GEOMETRY_LIB)/$*
	@$(TIMEIT) $(BIN)/stomach-geom --params $(DATA)/stomach.json $(GEOMETRY_ARGS_$*) --mesh-size $(GEOMETRY_MESH_SIZE) \
	  --out $(GEOMETRY_LIB)/$*/geometry 2>$(GEOMETRY_LIB)/$*/stomach-geom.err > $(GEOMETRY_LIB)/$*/stomach-geom.log \
	  || { cat $(GEOMETRY_LIB)/$*/stomach-geom.err; exit 1; }
	@grep -E "wall .* peak RSS" $(GEOMETRY_LIB)/$*/stomach-geom.err || true

$(GEOMETRY_LIB)/%/fibers/stomach_fibers.vtu: $(GEOMETRY_LIB)/%/geometry/stomach.msh $(BIN)/fiber-assign $(DATA)/fibers.json \
                                              $(DATA)/lm_guide_curves.json
	$(BIN)/fiber-assign --mesh $< --planes $(GEOMETRY_LIB)/$*/geometry/planes.json --params $(DATA)/fibers.json \
	  --guide-curves $(DATA)/lm_guide_curves.json --out $(GEOMETRY_LIB)/$*/fibers --quiet

$(GEOMETRY_LIB)/%/stomach_midplane.png: $(GEOMETRY_LIB)/%/geometry/stomach.msh $(REPO)/pipelines/midplane.gp
	gnuplot -e "csv='$(GEOMETRY_LIB)/$*/geometry/stomach_midplane.csv'; png='$@.tmp'; title='$*: section in its symmetry (or bend) plane'" \
	  $(REPO)/pipelines/midplane.gp && mv $@.tmp $@

.PHONY: geometries
geometries: $(foreach g,$(GEOMETRY_NAMES),$(GEOMETRY_LIB)/$(g)/fibers/stomach_fibers.vtu $(GEOMETRY_LIB)/$(g)/stomach_midplane.png)
	@for g in $(GEOMETRY_NAMES); do \
	  awk -v g=$$g '/^Table 1 measured/ { m = 1 } m && /cavity volume/ { v = $$3 } /^mesh:/ { t = $$4 } \
	    END { printf "geometries: %-13s cavity %s L measured on the mesh, %s tets\n", g, v, t }' \
	    $(GEOMETRY_LIB)/$$g/stomach-geom.log; \
	done
	@echo "geometries: open $(GEOMETRY_LIB)/<name>/fibers/stomach_fibers.vtu in ParaView; section pictures $(GEOMETRY_LIB)/<name>/stomach_midplane.png"
