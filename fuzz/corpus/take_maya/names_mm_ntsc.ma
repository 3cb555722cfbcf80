//Maya ASCII 2017 scene
//Name: seed.ma
requires maya "2017";
currentUnit -l millimeter -a degree -t ntsc;
createNode transform -s -n "persp";
	setAttr ".t" -type "double3" 9 76 40 ;
createNode camera -s -n "perspShape" -p "persp";
createNode transform -n "MoCap";
createNode transform -n "v9" -p "MoCap";
createNode transform -n "v11" -p "MoCap";
createNode transform -n "v13" -p "MoCap";
createNode animCurveTL -n "v9_translateX";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 -2.5 4.4000000000000004 -2.5
		 4.8000000000000007 -2.5;
createNode animCurveTL -n "v9_translateY";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 -2.5 4.4000000000000004 -2.6000000000000001
		 4.8000000000000007 -2.7000000000000002;
createNode animCurveTL -n "v9_translateZ";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 1.375 4.4000000000000004 1.375
		 4.8000000000000007 1.375;
createNode animCurveTL -n "v11_translateX";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 -0.5 4.4000000000000004 -0.45792645075960514
		 4.8000000000000007 -0.41585290151921034;
createNode animCurveTL -n "v11_translateY";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 -2.5 4.4000000000000004 -2.5
		 4.8000000000000007 -2.5;
createNode animCurveTL -n "v11_translateZ";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 1.675 4.4000000000000004 1.675
		 4.8000000000000007 1.675;
createNode animCurveTL -n "v13_translateX";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 1.5 4.4000000000000004 1.5454648713412842
		 4.8000000000000007 1.5909297426825681;
createNode animCurveTL -n "v13_translateY";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 -2.5 4.4000000000000004 -2.5
		 4.8000000000000007 -2.5;
createNode animCurveTL -n "v13_translateZ";
	setAttr ".tan" 18;
	setAttr -s 3 ".ktv";
	setAttr ".ktv[0:2]" 
		 4 1.575 4.4000000000000004 1.575
		 4.8000000000000007 1.575;
// End of seed.ma
