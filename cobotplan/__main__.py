from cobotplan.cli import main

main()
