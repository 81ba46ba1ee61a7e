# Geometry of the robot from config: Fig. 1, Fig. 8, Table 1.


rule fig01_kinematic_model:
    output:
        report("figures/fig01_kinematic_model.png", caption="../report/fig01.rst", category="Geometry"),
    params:
        robot=config["robot"],
        figure=config["figures"],
    benchmark:
        bench("fig01_kinematic_model")
    log:
        log_path("fig01_kinematic_model"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig01_kinematic_model.py"


rule fig08_robot_structure:
    output:
        report("figures/fig08_robot_structure.png", caption="../report/fig08.rst", category="Geometry"),
    params:
        robot=config["robot"],
        figure=config["figures"],
    benchmark:
        bench("fig08_robot_structure")
    log:
        log_path("fig08_robot_structure"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/fig08_robot_structure.py"


rule table01_geometry:
    input:
        printed=repo_path("workflow/data/table1_printed.csv"),
    output:
        csv=report("reports/table01_geometry.csv", caption="../report/table01.rst", category="Geometry"),
        md="reports/table01_geometry.md",
    params:
        robot=config["robot"],
    benchmark:
        bench("table01_geometry")
    log:
        log_path("table01_geometry"),
    conda:
        "../envs/cablefk.yaml"
    script:
        "../scripts/table01_geometry.py"


localrules: fig01_kinematic_model, fig08_robot_structure, table01_geometry

ALL_TARGETS += [
    "figures/fig01_kinematic_model.png",
    "figures/fig08_robot_structure.png",
    "reports/table01_geometry.csv",
]
