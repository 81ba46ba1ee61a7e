# Geometry of the robot from config: Fig. 1, Fig. 8, Table 1.


rule fig01_kinematic_model:
    output:
        report("figures/fig01_kinematic_model.png", caption="../report/fig01.rst", category="Geometry"),
    params:
        robot=config["robot"],
        figure=config["figures"],
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        bench("fig01_kinematic_model")
    log:
        "results/logs/fig01_kinematic_model.log",
    script:
        "../scripts/fig01_kinematic_model.py"


rule fig08_robot_structure:
    output:
        report("figures/fig08_robot_structure.png", caption="../report/fig08.rst", category="Geometry"),
    params:
        robot=config["robot"],
        figure=config["figures"],
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        bench("fig08_robot_structure")
    log:
        "results/logs/fig08_robot_structure.log",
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
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    benchmark:
        bench("table01_geometry")
    log:
        "results/logs/table01_geometry.log",
    script:
        "../scripts/table01_geometry.py"


localrules: fig01_kinematic_model, fig08_robot_structure, table01_geometry

ALL_TARGETS += [
    "figures/fig01_kinematic_model.png",
    "figures/fig08_robot_structure.png",
    "reports/table01_geometry.csv",
]
