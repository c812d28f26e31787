"""``grader merge DIR... --out DIR``: the one gradebook of a class graded in shards (grader grade --shard I/N)."""

NEEDS_COURSE = False  # it reads the shards' folders only
HELP = "merge the --out folders of 'grader grade --shard I/N' runs into one gradebook"
DESCRIPTION = """\
Each DIR is the --out of one 'grader grade ... --shard I/N' run (it holds shard.json). All N
shards must be given, once each, graded from the same class with the same grader, assignments,
references and options. Writes --out DIR/grades.csv, exactly as one 'grader grade' run over the
whole class writes it, and DIR/<student>/result.json for every student.

exit status: 0 merged, 1 merged but some students have no result yet (rerun their shard, then
merge again), 2 refused (a shard missing or given twice, shards of different classes or grader
data, an unreadable shard.json, --out one of the shards)."""


def configure(p):
    p.add_argument("shards", metavar="DIR", nargs="+", help="the --out folder of each shard")
    p.add_argument("--out", metavar="DIR", required=True, help="where the merged gradebook goes")


def run(args):
    from .command import run as _run

    return _run(args)
